#pragma once
// Runs the furrow binary as a user would and captures what it printed.

#include <cstdint>
#include <string>
#include <vector>

namespace furrow::testing {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs build/bin/furrow with `arguments` from the source directory (so relative config paths
/// work as in the README) and waits for it.
ProcessResult run_furrow(const std::vector<std::string>& arguments);

/// Runs furrow with no file allowed to grow beyond `max_file_bytes`: its writes then fail as
/// on a full disk.
ProcessResult run_furrow_with_file_limit(const std::vector<std::string>& arguments,
                                         std::uint64_t max_file_bytes);

/// Starts furrow, sends `signal_number` after `delay_s`, waits, returns what it printed.
ProcessResult run_furrow_and_signal(const std::vector<std::string>& arguments, double delay_s,
                                    int signal_number);

std::string read_file(const std::string& path);

/// The number after the path of keys in summary.json, each key searched after the previous
/// one (the summary's layout is fixed, docs/outputs.md); NaN for null, a test failure if absent.
double json_number(const std::string& json, const std::vector<std::string>& keys);
std::string temporary_directory(const std::string& name);

}  // namespace furrow::testing
