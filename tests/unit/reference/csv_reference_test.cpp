// Contract of CsvReference and write_csv: a user-editable file format for references, its
// interpolation, its error messages, and a lossless-enough round trip of the figure-8.

#include "furrow/reference/csv_reference.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "allocation_counter.hpp"
#include "furrow/reference/figure8_reference.hpp"

namespace furrow::reference {
namespace {

namespace fs = std::filesystem;
using model::state::psii;
using model::state::psit;
using model::state::v;
using model::state::xi;
using model::state::xt;
using model::state::yi;
using model::state::yt;

constexpr const char* kHeader = "t,xt,yt,psit,xi,yi,psii,v,segment";

/// A directory of its own for each test, removed afterwards.
class CsvReferenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("furrow_csv_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string error_of(const std::string& text) const {
    const fs::path path = write("bad.csv", text);
    const Result<CsvReference> loaded = CsvReference::load(path);
    EXPECT_FALSE(loaded.is_ok());
    return loaded.error();
  }
  std::string bad() const { return (dir_ / "bad.csv").string(); }

  fs::path dir_;
  double sink_ = 0.0;  // keeps sampled values observable
};

TEST_F(CsvReferenceTest, RoundTripOfTheFigure8MatchesItWithinInterpolationTolerance) {
  Figure8Options options;
  options.laps = 2;
  const Figure8Reference figure8(options, model::VehicleConstants{});
  constexpr double kPeriodS = 0.01;
  const fs::path path = dir_ / "figure8.csv";
  const Result<std::size_t> written = write_csv(figure8, kPeriodS, path);
  ASSERT_TRUE(written.is_ok()) << written.error();
  // Rows at 0, 0.01, ..., 181.33 and the end 181.338...: floor(T / p) + 2 when T is not a
  // multiple of p.
  EXPECT_EQ(written.value(), static_cast<std::size_t>(figure8.duration_s() / kPeriodS) + 2);

  const Result<CsvReference> loaded = CsvReference::load(path);
  ASSERT_TRUE(loaded.is_ok()) << loaded.error();
  const CsvReference& csv = loaded.value();
  EXPECT_EQ(csv.size(), written.value());
  // Shortest round-trip decimals: the samples themselves come back bit for bit.
  EXPECT_EQ(csv.duration_s(), figure8.duration_s());
  EXPECT_EQ(csv.at(0.0).state, figure8.at(0.0).state);
  EXPECT_EQ(csv.at(csv.duration_s()).state, figure8.at(figure8.duration_s()).state);

  // Between samples (p = 0.01 s), linear interpolation of a position errs by at most
  // p^2 / 8 max|p''|; across a kink of its velocity by at most p |jump| / 4. The tractor's
  // |p''| = v^2 / R = 0.167 m/s^2: 2.1e-6 m, tolerance 5e-6 m. The trailer (forward hitch, its
  // wheel 1.3 m behind a hinge 1.1 m ahead of the tractor's rear wheel) has a velocity that
  // jumps with the curvature by L^d v / R = 0.183 m/s at a junction: 4.6e-4 m, tolerance
  // 4.7e-4 m. Headings: the tractor's is piecewise linear in time (exact but for the sample
  // straddling a junction, which rounds the corner by p v / (4 R) = 4.2e-4 rad); the
  // trailer's rate jumps by v L^d / (L^i R) = 0.141 rad/s there: p 0.141 / 4 = 3.5e-4 rad.
  double max_tractor_position_m = 0.0;
  double max_trailer_position_m = 0.0;
  double max_trailer_yaw_rad = 0.0;
  double max_tractor_yaw_rad = 0.0;
  int mislabelled = 0;
  for (double t = 0.0; t <= figure8.duration_s(); t += 0.0037) {
    const ReferencePoint a = figure8.at(t);
    const ReferencePoint b = csv.at(t);
    max_tractor_position_m = std::max(
        max_tractor_position_m, std::hypot(a.state(xt) - b.state(xt), a.state(yt) - b.state(yt)));
    max_trailer_position_m = std::max(
        max_trailer_position_m, std::hypot(a.state(xi) - b.state(xi), a.state(yi) - b.state(yi)));
    max_tractor_yaw_rad = std::max(max_tractor_yaw_rad, std::abs(a.state(psit) - b.state(psit)));
    max_trailer_yaw_rad = std::max(max_trailer_yaw_rad, std::abs(a.state(psii) - b.state(psii)));
    EXPECT_EQ(b.state(v), 1.0);
    mislabelled += a.segment != b.segment;
  }
  EXPECT_LT(max_tractor_position_m, 5e-6);
  EXPECT_LT(max_trailer_position_m, 4.7e-4);
  EXPECT_LT(max_tractor_yaw_rad, 4.2e-4);
  EXPECT_LT(max_trailer_yaw_rad, 3.6e-4);
  // A label changes at the row at or after a junction: only queries inside the one period
  // before each of the 7 junctions can differ, 0.01 / 0.0037 = 2.7 -> at most 3 each.
  EXPECT_LE(mislabelled, 7 * 3);
  // Sampling is allocation-free.
  EXPECT_EQ(furrow::testing::allocations_during([&] {
              for (double t = -1.0; t < csv.duration_s() + 1.0; t += 0.0731) {
                sink_ += csv.at(t).state(xt);
              }
            }),
            0);
  // After the end both stop at the last point.
  EXPECT_EQ(csv.at(1e6).state(v), 0.0);
  EXPECT_EQ(csv.at(1e6).state.head<6>(), figure8.at(1e6).state.head<6>());
}

TEST_F(CsvReferenceTest, InterpolatesLinearlyUnwrapsAnglesAndAcceptsAnyColumnOrder) {
  // Columns shuffled and padded, a comment, a blank line, CRLF line ends; psit crosses +-pi.
  const fs::path path = write("hand.csv",
                              "# exported by hand\r\n"
                              " segment , v, t, xt, yt, psit, xi, yi, psii\r\n"
                              "\r\n"
                              "straight, 1.0, 0.0, 0.0, 0.0, 3.1, -2.4, 0.0, 0.0\r\n"
                              "curve,    2.0, 2.0, 2.0, 1.0, -3.1, -0.4, 1.0, 6.2\r\n"
                              "straight, +3, 3.0, 2.5, 4.0, -3.0, 0.0, 4.0, 6.0\r\n");
  const Result<CsvReference> loaded = CsvReference::load(path);
  ASSERT_TRUE(loaded.is_ok()) << loaded.error();
  const CsvReference& ref = loaded.value();
  EXPECT_EQ(ref.size(), 3u);
  EXPECT_EQ(ref.start_s(), 0.0);
  EXPECT_EQ(ref.duration_s(), 3.0);

  // Halfway between rows 1 and 2: plain averages for positions and speed.
  const ReferencePoint mid = ref.at(1.0);
  EXPECT_DOUBLE_EQ(mid.state(xt), 1.0);
  EXPECT_DOUBLE_EQ(mid.state(yt), 0.5);
  EXPECT_DOUBLE_EQ(mid.state(xi), -1.4);
  EXPECT_DOUBLE_EQ(mid.state(v), 1.5);
  // -3.1 is read as 2 pi - 3.1 = 3.183185307179586 (0.083 rad past +pi, not 6.2 rad back), so
  // the midpoint is (3.1 + 3.183185307179586) / 2 = pi. psii 6.2 after 0.0 unwraps to
  // 6.2 - 2 pi = -0.08318530717958623; the midpoint is -0.04159265358979312.
  EXPECT_NEAR(mid.state(psit), std::numbers::pi, 1e-15);
  EXPECT_NEAR(mid.state(psii), -0.04159265358979312, 1e-15);
  EXPECT_EQ(mid.segment, Segment::straight);  // the label of the row at or before t
  // A quarter of the way from row 2 to row 3: psit from 3.183185 to 2 pi - 3.0 = 3.283185.
  const ReferencePoint late = ref.at(2.25);
  EXPECT_NEAR(late.state(psit), 3.183185307179586 + 0.25 * 0.1, 1e-14);
  EXPECT_DOUBLE_EQ(late.state(v), 2.25);
  EXPECT_EQ(late.segment, Segment::curve);
  EXPECT_EQ(ref.at(2.0).segment, Segment::curve);

  // Before the first row: the first row; at the last row: the last row; after it, v = 0.
  EXPECT_EQ(ref.at(-5.0).state(xi), -2.4);
  EXPECT_EQ(ref.at(-5.0).time_s, -5.0);
  EXPECT_EQ(ref.at(std::numeric_limits<double>::quiet_NaN()).state(xi), -2.4);
  EXPECT_EQ(ref.at(3.0).state(v), 3.0);
  EXPECT_EQ(ref.at(3.0).segment, Segment::straight);
  EXPECT_EQ(ref.at(3.5).state(v), 0.0);
  EXPECT_EQ(ref.at(3.5).state(yt), 4.0);
}

TEST_F(CsvReferenceTest, ASingleRowIsAStandingReference) {
  const fs::path path = write("one.csv", std::string(kHeader) + "\n5,1,2,0.5,0,0,0.5,0.8,curve\n");
  const Result<CsvReference> loaded = CsvReference::load(path);
  ASSERT_TRUE(loaded.is_ok()) << loaded.error();
  EXPECT_EQ(loaded.value().duration_s(), 5.0);
  EXPECT_EQ(loaded.value().at(0.0).state(v), 0.8);
  EXPECT_EQ(loaded.value().at(5.0).state(xt), 1.0);
  EXPECT_EQ(loaded.value().at(6.0).state(v), 0.0);
  EXPECT_EQ(loaded.value().at(6.0).segment, Segment::curve);
}

TEST_F(CsvReferenceTest, ReportsEachProblemWithFileLineAndColumn) {
  const std::string row = "0,0,0,0,-2.4,0,0,1,straight\n";
  const std::string expected_header = " (expected t,xt,yt,psit,xi,yi,psii,v,segment)";

  EXPECT_EQ(error_of(""), bad() + ": no header line" + expected_header);
  EXPECT_EQ(error_of("# only a comment\n\n"), bad() + ": no header line" + expected_header);
  EXPECT_EQ(error_of(std::string(kHeader) + "\n"),
            bad() + ":1: the header is not followed by any data row");
  EXPECT_EQ(error_of("t,xt,yt,psit,xi,yi,v,segment\n" + row),
            bad() + ":1: missing column 'psii'" + expected_header);
  EXPECT_EQ(error_of("# c\nt,xt,yt,psit,v,segment\n" + row),
            bad() + ":2: missing columns 'xi', 'yi', 'psii'" + expected_header);
  EXPECT_EQ(error_of("t,xt,yt,psit,xi,yi,psii,v,segment,speed\n" + row),
            bad() + ":1:35: unknown column 'speed'" + expected_header);
  EXPECT_EQ(error_of("t,xt,yt,psit,xi,yi,psii,v, xt,segment\n" + row),
            bad() + ":1:28: duplicate column 'xt'");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,0,0,0,-2.4,0,0,1\n"),
            bad() + ":3: expected 9 fields, found 8");
  // Column numbers point at the first character of the trimmed value.
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,  abc,0,0,-2.4,0,0,1,straight\n"),
            bad() + ":3:5: column 'xt': 'abc' is not a number");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,0,0,0,-2.4,0,0,1.5m,straight\n"),
            bad() + ":3:18: column 'v': '1.5m' is not a number");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,0,0,,-2.4,0,0,1,straight\n"),
            bad() + ":3:7: column 'psit': '' is not a number");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,0,0,0,-2.4,nan,0,1,straight\n"),
            bad() + ":3:14: column 'yi': 'nan' is not a finite number");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "1,0,0,0,-2.4,0,0,1,Curve\n"),
            bad() + ":3:20: column 'segment': 'Curve' is neither 'straight' nor 'curve'");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n0.2,0,0,0,-2.4,0,0,1,straight\n" +
                     "0.1,0,0,0,-2.4,0,0,1,straight\n"),
            bad() + ":3:1: time 0.1 is not after 0.2 on line 2; times must increase strictly");
  EXPECT_EQ(error_of(std::string(kHeader) + "\n" + row + "\n# pause\n" +
                     "0.0,0,0,0,-2.4,0,0,1,straight\n"),
            bad() + ":5:1: time 0.0 is not after 0 on line 2; times must increase strictly");

  const fs::path missing = dir_ / "absent.csv";
  EXPECT_EQ(CsvReference::load(missing).error(), missing.string() + ": cannot open for reading");
}

TEST_F(CsvReferenceTest, WriterRejectsABadPeriodAndAnUnwritablePath) {
  const Figure8Reference figure8(Figure8Options{}, model::VehicleConstants{});
  const fs::path path = dir_ / "out.csv";
  EXPECT_EQ(write_csv(figure8, 0.0, path).error(),
            path.string() + ": period_s must be a finite number >= 1e-06, got 0");
  EXPECT_EQ(write_csv(figure8, std::nan(""), path).error(),
            path.string() + ": period_s must be a finite number >= 1e-06, got nan");
  EXPECT_EQ(write_csv(figure8, 1e-6, path).error(),
            path.string() + ": 90669181 rows exceed the limit of 10000000; use a larger period_s");
  const fs::path nowhere = dir_ / "no_such_dir" / "out.csv";
  EXPECT_EQ(write_csv(figure8, 0.1, nowhere).error(),
            nowhere.string() + ": cannot open for writing");
  EXPECT_FALSE(fs::exists(path));

  // A period longer than the reference still writes its start and its end.
  const Result<std::size_t> two = write_csv(figure8, 1000.0, path);
  ASSERT_TRUE(two.is_ok()) << two.error();
  EXPECT_EQ(two.value(), 2u);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, kHeader);
  std::string first;
  std::getline(in, first);
  // The trailer wheel at L^d - L^i = 1.1 - 1.3 = -0.19999999999999996 in binary; the writer
  // keeps every bit.
  EXPECT_EQ(first, "0,0,0,0,-0.19999999999999996,0,0,1,straight");
}

// Negative control: the counter this file relies on sees a dynamic Eigen temporary, the
// regression a tick path is most likely to bring, so the tests above can fail.
TEST(CsvReferenceTestNegativeControl, TheCounterSeesAnEigenTemporary) {
  EXPECT_GT(::furrow::testing::allocations_of_an_eigen_temporary(), 0);
}

}  // namespace
}  // namespace furrow::reference
