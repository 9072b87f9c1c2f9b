#pragma once
// Child processes for the field rehearsal: start a binary of the build tree with arguments
// from the source directory, watch what it prints, signal it, collect its exit code.

#include <sys/types.h>

#include <string>
#include <vector>

namespace furrow::testing {

class ChildProcess {
 public:
  /// Starts FURROW_BINARY_DIR/bin/<binary> with `arguments`; stdout and stderr go to files
  /// under `output_prefix` (.out, .err).
  ChildProcess(const std::string& binary, const std::vector<std::string>& arguments,
               const std::string& output_prefix);
  ~ChildProcess();  ///< Kills the child if it still runs.
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits until stderr contains `text` or `timeout_s` passed; true when it appeared.
  bool wait_for_stderr(const std::string& text, double timeout_s) const;
  void signal(int signal_number) const;
  /// Waits up to `timeout_s`; returns the exit code (128 + signal when killed), or -1 when the
  /// child still runs.
  int wait(double timeout_s);
  bool running() const { return !exited_; }

  std::string out() const;
  std::string err() const;

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
  std::string out_path_, err_path_;
};

std::string read_text_file(const std::string& path);
/// A directory of the build tree private to this process (ctest runs cases in parallel).
std::string private_directory(const std::string& name);

}  // namespace furrow::testing
