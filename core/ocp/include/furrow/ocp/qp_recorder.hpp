#pragma once
// Records the QPs a controller solves, for the field as much as for tests: open() opens the
// file and allocates room for `capacity` QPs with their solutions; offer() (the tick path) copies
// every `every`-th QP into that room without allocating or writing; flush() writes them as a QP
// sequence file (docs/qp-file-format.md), read back by read_qp_sequence_file().

#include <filesystem>
#include <fstream>
#include <vector>

#include "furrow/ocp/ocp_qp.hpp"
#include "furrow/ocp/qp_file.hpp"

namespace furrow::ocp {

struct QpRecorderOptions {
  std::filesystem::path path;  ///< Truncated by open().
  int every = 1;               ///< Keep the 1st, (every + 1)-th, ... QP offered.
  int capacity = 1000;         ///< QPs kept at most; later ones are counted as dropped.
};

class QpRecorder {
 public:
  /// Throws std::invalid_argument for every < 1 or capacity < 1 and std::runtime_error naming
  /// the path when it cannot be opened for writing.
  void open(const QpRecorderOptions& options, const OcpQpDimensions& dimensions);
  bool is_open() const noexcept { return out_.is_open(); }

  /// Copies `qp` and `solution` when their turn has come and there is room. Never allocates,
  /// never throws; a QP of other sizes is dropped.
  void offer(const OcpQp& qp, const OcpQpSolution& solution) noexcept;

  /// Writes what was recorded and closes the file; a second call does nothing.
  QpFileStatus flush();

  long offered() const noexcept { return offered_; }
  int recorded() const noexcept { return recorded_; }
  long dropped() const noexcept { return dropped_; }

 private:
  QpRecorderOptions options_;
  OcpQpDimensions dimensions_{};
  std::ofstream out_;
  std::vector<OcpQp> qps_;
  std::vector<OcpQpSolution> solutions_;
  long offered_ = 0;
  int recorded_ = 0;
  long dropped_ = 0;
};

}  // namespace furrow::ocp
