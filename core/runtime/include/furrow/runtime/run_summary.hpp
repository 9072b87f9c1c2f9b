#pragma once
// summary.json and the result table printed at the end of a run (docs/outputs.md).

#include <filesystem>
#include <ostream>
#include <string>

#include "furrow/runtime/control_loop.hpp"
#include "furrow/runtime/status.hpp"

namespace furrow::runtime {

struct RunIdentity {
  std::string config_path;
  std::string estimator_type;
  std::string controller_type;
  std::string hardware_type;
  double period_s = 0.2;
  std::string mode;
  std::uint64_t seed = 0;
};

/// Writes summary.json (to a temporary name, then renamed, so a reader never sees half a file).
Status write_summary_json(const std::filesystem::path& path, const RunIdentity& identity,
                          const RunReport& report, int exit_code);

/// The run's non-ok statuses by kind (nothing when there were none), for stderr.
void print_event_summary(std::ostream& out, const EventSummary& events);

/// The paper's layout: Euclidean errors per body and segment in cm, then phase times in us.
void print_result_table(std::ostream& out, const RunIdentity& identity, const RunReport& report);

}  // namespace furrow::runtime
