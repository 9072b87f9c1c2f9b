#include "results_script.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "furrow/runtime/cli.hpp"

extern char** environ;

#ifndef FURROW_INSTALL_PLOT_DIR
#error "FURROW_INSTALL_PLOT_DIR must be defined by the build (core/runtime/CMakeLists.txt)"
#endif

namespace furrow::runtime {

namespace {

constexpr int kScriptRunData = 11;       // furrow_runs.EXIT_RUN_DATA
constexpr int kScriptNoMatplotlib = 10;  // furrow_plot.EXIT_NO_MATPLOTLIB

/// The scripts' directory: share/furrow/plot next to the binary (build tree and install), then
/// the compiled-in install prefix.
std::filesystem::path script_directory() {
  boost::dll::fs::error_code ec;
  const boost::dll::fs::path program = boost::dll::program_location(ec);
  if (!ec) {
    const std::filesystem::path beside =
        std::filesystem::path(program.parent_path().string()) / ".." / "share" / "furrow" / "plot";
    if (std::filesystem::exists(beside / "furrow_runs.py")) return beside.lexically_normal();
  }
  return FURROW_INSTALL_PLOT_DIR;
}

/// FURROW_PYTHON, else Debian's /usr/bin/python3 (the interpreter python3-matplotlib is
/// installed for; a python3 earlier on PATH, such as a pyenv shim, may lack it), else python3.
std::string interpreter() {
  const char* chosen = std::getenv("FURROW_PYTHON");
  if (chosen != nullptr && *chosen != '\0') return chosen;
  std::error_code ec;
  if (std::filesystem::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

int exit_code_of(const std::string& command, int status) {
  if (!WIFEXITED(status)) {
    std::cerr << "furrow " << command << ": the plotting script was killed by a signal\n";
    return kExitRuntimeFault;
  }
  switch (WEXITSTATUS(status)) {
    case 0:
      return kExitOk;
    case 2:
      return kExitUsage;
    case kScriptRunData:
      return kExitRunData;
    case kScriptNoMatplotlib:
      return kExitResultsTool;
    default:
      std::cerr << "furrow " << command << ": the script failed (exit status "
                << WEXITSTATUS(status) << ")\n";
      return kExitRuntimeFault;
  }
}

}  // namespace

int run_results_script(const std::string& command, const std::string& script,
                       const std::vector<std::string>& arguments) {
  const std::filesystem::path path = script_directory() / script;
  if (!std::filesystem::exists(path)) {
    std::cerr << "furrow " << command << ": " << path.string()
              << ": not found (installed with furrow in share/furrow/plot)\n";
    return kExitResultsTool;
  }
  const std::string python = interpreter();
  std::vector<std::string> words = {python, "-B", path.string()};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    std::cerr << "furrow " << command << ": cannot start " << python << ": "
              << std::strerror(spawned) << " (Debian: python3 and python3-matplotlib; "
              << "cmake/bootstrap.sh installs them)\n";
    return kExitResultsTool;
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return kExitRuntimeFault;
  }
  return exit_code_of(command, status);
}

}  // namespace furrow::runtime
