// RecordedLog: reads log.csv exactly (doubles round-trip), refuses a truncated or malformed
// log with its line (and column), and finds rows by time.
#include "furrow/replay/recorded_log.hpp"

#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <cmath>

#include "furrow/replay/replay_columns.hpp"
#include "replay_test_support.hpp"

namespace furrow::replay {
namespace {

using testing::log_header;
using testing::log_row;
using testing::write_log;

runtime::Status read(const std::string& name, const std::string& text, RecordedLog& log) {
  return RecordedLog::read(write_log(name, text), std::span(kMeasurementColumns), log);
}

TEST(RecordedLog, ReadsEveryRowAndAnEmptyFieldAsNaN) {
  RecordedLog log;
  const runtime::Status status =
      read("good.csv", log_header() + log_row(0.0, 1.5) + log_row(0.2, 2.5, false), log);
  ASSERT_TRUE(status) << status.message();
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.time_s(1), 0.2);
  EXPECT_EQ(log.at(0, log.index_of("meas_xt")), 1.5);
  EXPECT_TRUE(std::isnan(log.at(1, log.index_of("meas_xt"))));
  EXPECT_EQ(log.at(1, log.index_of("meas_v")), 2.5);
  EXPECT_TRUE(std::isnan(log.at(0, log.index_of("segment"))));  // Text, not read as a number.
  EXPECT_EQ(log.line_of(1), 3u);
}

TEST(RecordedLog, ShortestRoundTripTextGivesBackTheSameDouble) {
  // The log writer prints doubles with std::to_chars' shortest round-trip form.
  const double awkward = 0.1 + 0.2;  // 0.30000000000000004
  std::array<char, 32> text{};
  const auto end = std::to_chars(text.data(), text.data() + text.size(), awkward).ptr;
  std::string row = log_row(0.0, 1.0);
  row.replace(row.find(",straight,") + 10, 8, std::string(text.data(), end));
  RecordedLog log;
  ASSERT_TRUE(read("exact.csv", log_header() + row, log));
  EXPECT_EQ(log.at(0, log.index_of("meas_xt")), awkward);
  EXPECT_NE(log.at(0, log.index_of("meas_xt")), 0.3);  // Negative control: 0.3 is another double.
}

TEST(RecordedLog, TruncatedLastLineNamesItsLine) {
  RecordedLog log;
  std::string text = log_header() + log_row(0.0, 1.0) + log_row(0.2, 1.0);
  text.resize(text.size() - 10);
  const runtime::Status status = read("truncated.csv", text, log);
  ASSERT_FALSE(status);
  EXPECT_EQ(status.message(), write_log("truncated.csv", text).string() +
                                  ":3: last line has no newline: the log is truncated");
}

TEST(RecordedLog, RowWithTooFewFieldsNamesItsLine) {
  RecordedLog log;
  const runtime::Status status =
      read("short.csv", log_header() + log_row(0.0, 1.0) + "0.2,straight,1,2\n", log);
  ASSERT_FALSE(status);
  EXPECT_NE(status.message().find("short.csv:3: expected 25 fields as in the header, got 4"),
            std::string::npos)
      << status.message();
}

TEST(RecordedLog, NonNumericMeasurementNamesLineColumnAndKey) {
  RecordedLog log;
  std::string row = log_row(0.2, 1.0);
  row.replace(row.find(",straight,") + 10, 8, "abc");
  const runtime::Status status = read("bad.csv", log_header() + log_row(0.0, 1.0) + row, log);
  ASSERT_FALSE(status);
  EXPECT_NE(status.message().find("bad.csv:3:19: meas_xt: 'abc' is not a finite number"),
            std::string::npos)
      << status.message();
}

TEST(RecordedLog, MissingMeasurementColumnIsRefusedAtTheHeader) {
  RecordedLog log;
  std::string header = log_header();
  header.replace(header.find("meas_hp"), 7, "meas_XX");
  const runtime::Status status = read("column.csv", header + log_row(0.0, 1.0), log);
  ASSERT_FALSE(status);
  EXPECT_NE(status.message().find("column.csv:1: missing column 'meas_hp'"), std::string::npos)
      << status.message();
}

TEST(RecordedLog, TimeThatDoesNotIncreaseIsRefused) {
  RecordedLog log;
  const runtime::Status status =
      read("time.csv", log_header() + log_row(0.2, 1.0) + log_row(0.2, 1.0), log);
  ASSERT_FALSE(status);
  EXPECT_NE(status.message().find("time.csv:3:1: t: 0.200000 does not follow"), std::string::npos)
      << status.message();
}

TEST(RecordedLog, EmptyAndHeaderOnlyFilesAreRefused) {
  RecordedLog log;
  EXPECT_NE(read("empty.csv", "", log).message().find(":1: empty file"), std::string::npos);
  EXPECT_NE(read("header.csv", log_header(), log).message().find(":1: no rows after the header"),
            std::string::npos);
  EXPECT_NE(RecordedLog::read("/nonexistent/log.csv", std::span(kMeasurementColumns), log)
                .message()
                .find("/nonexistent/log.csv: cannot open"),
            std::string::npos);
}

TEST(RecordedLog, RowAtFindsTheLastRowAtOrBeforeTheTime) {
  RecordedLog log;
  ASSERT_TRUE(
      read("times.csv", log_header() + log_row(0.0, 1) + log_row(0.2, 2) + log_row(0.4, 3), log));
  EXPECT_EQ(log.row_at(-0.1, 0), RecordedLog::npos);
  EXPECT_EQ(log.row_at(0.0, 0), 0u);
  EXPECT_EQ(log.row_at(0.3, 0), 1u);
  EXPECT_EQ(log.row_at(2.0 * 0.2, 1), 2u);  // k x period within 1 ns of the recorded 0.4.
  EXPECT_EQ(log.row_at(9.0, 0), 2u);
  EXPECT_EQ(log.row_at(0.1, 2), 0u);  // Searching again when time goes back.
}

}  // namespace
}  // namespace furrow::replay
