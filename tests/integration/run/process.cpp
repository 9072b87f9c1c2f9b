#include "process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace furrow::testing {

namespace {

pid_t spawn(const std::vector<std::string>& arguments, const std::string& out_path,
            const std::string& err_path, std::uint64_t max_file_bytes = 0) {
  const std::string binary = std::string(FURROW_BINARY_DIR) + "/bin/furrow";
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    if (chdir(FURROW_SOURCE_DIR) != 0) _exit(127);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    if (max_file_bytes > 0) {
      // write(2) past the limit fails with EFBIG, as on a full disk, instead of raising SIGXFSZ.
      signal(SIGXFSZ, SIG_IGN);
      rlimit limit{};
      getrlimit(RLIMIT_FSIZE, &limit);
      limit.rlim_cur = static_cast<rlim_t>(max_file_bytes);
      setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(binary.c_str()));
    for (const auto& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    execv(binary.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

ProcessResult collect(pid_t pid, const std::string& out_path, const std::string& err_path) {
  int status = 0;
  waitpid(pid, &status, 0);
  ProcessResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

std::string capture_prefix() {
  static int counter = 0;
  return temporary_directory("process") + "/" + std::to_string(counter++);
}

}  // namespace

std::string read_file(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

double json_number(const std::string& json, const std::vector<std::string>& keys) {
  std::size_t at = 0;
  for (const auto& key : keys) {
    at = json.find("\"" + key + "\"", at);
    if (at == std::string::npos) {
      ADD_FAILURE() << "summary.json has no key " << key;
      return std::nan("");
    }
    at += key.size() + 2;
  }
  at = json.find(':', at) + 1;
  while (json[at] == ' ') ++at;
  if (json.compare(at, 4, "null") == 0) return std::nan("");
  return std::stod(json.substr(at));
}

std::string temporary_directory(const std::string& name) {
  // ctest runs each test case in its own process, several at once: the pid keeps their
  // directories apart.
  const std::filesystem::path path = std::filesystem::path(FURROW_BINARY_DIR) / "test-output" /
                                     (name + "-" + std::to_string(getpid()));
  std::filesystem::create_directories(path);
  return path.string();
}

ProcessResult run_furrow(const std::vector<std::string>& arguments) {
  const std::string prefix = capture_prefix();
  return collect(spawn(arguments, prefix + ".out", prefix + ".err"), prefix + ".out",
                 prefix + ".err");
}

ProcessResult run_furrow_with_file_limit(const std::vector<std::string>& arguments,
                                         std::uint64_t max_file_bytes) {
  const std::string prefix = capture_prefix();
  return collect(spawn(arguments, prefix + ".out", prefix + ".err", max_file_bytes),
                 prefix + ".out", prefix + ".err");
}

ProcessResult run_furrow_and_signal(const std::vector<std::string>& arguments, double delay_s,
                                    int signal_number) {
  const std::string prefix = capture_prefix();
  const pid_t pid = spawn(arguments, prefix + ".out", prefix + ".err");
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  kill(pid, signal_number);
  return collect(pid, prefix + ".out", prefix + ".err");
}

}  // namespace furrow::testing
