#pragma once
// Runs the Python scripts behind `furrow compare` and `furrow plot` (installed with the SDK in
// share/furrow/plot): finds them next to the binary, starts python3 and maps their exit status
// onto furrow's exit codes.

#include <string>
#include <vector>

namespace furrow::runtime {

/// Runs `python3 <plot dir>/<script> <arguments>...` (the interpreter: FURROW_PYTHON, else
/// /usr/bin/python3, else python3 on PATH)
/// and returns furrow's exit code: 0, 2 usage, 10 python3, matplotlib or the scripts missing,
/// 11 a run directory's file or column missing or malformed. `command` prefixes messages.
int run_results_script(const std::string& command, const std::string& script,
                       const std::vector<std::string>& arguments);

}  // namespace furrow::runtime
