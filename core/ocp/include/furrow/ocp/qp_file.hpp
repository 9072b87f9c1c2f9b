#pragma once
// A human-readable text file holding one OcpQp and, optionally, a solution of it, so that a QP met
// inside the loop can be reproduced and solved outside it. Format: docs/qp-file-format.md.

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "furrow/ocp/ocp_qp.hpp"

namespace furrow::ocp {

struct QpFileStatus {
  bool ok = true;
  std::string message;  ///< Empty when ok; otherwise names the line and what was expected.
};

struct QpFileContents {
  OcpQp qp;
  std::optional<OcpQpSolution> solution;
};

/// Writes `qp` (and `solution` when given) with 17 significant digits, so that reading it back
/// reproduces every double exactly; infinite bounds are written as inf / -inf.
void write_qp(std::ostream& out, const OcpQp& qp, const OcpQpSolution* solution = nullptr);
QpFileStatus write_qp_file(const std::filesystem::path& path, const OcpQp& qp,
                           const OcpQpSolution* solution = nullptr);

/// Parses a QP file; on failure `contents` is unspecified and the status says where and why.
QpFileStatus read_qp(std::istream& in, QpFileContents& contents);
QpFileStatus read_qp_file(const std::filesystem::path& path, QpFileContents& contents);

/// A QP sequence file (what QpRecorder writes): QP documents one after another, each as above.
/// An empty file is an empty sequence. A failure names the QP (counted from 1) and the line.
QpFileStatus read_qp_sequence(std::istream& in, std::vector<QpFileContents>& sequence);
QpFileStatus read_qp_sequence_file(const std::filesystem::path& path,
                                   std::vector<QpFileContents>& sequence);

}  // namespace furrow::ocp
