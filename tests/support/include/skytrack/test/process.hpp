#pragma once
// A child process for system tests: started with argv (no shell), its stdout and stderr captured to
// files in a directory the test owns, stopped (SIGTERM, then SIGKILL after a grace time) when the
// Process goes out of scope, so nothing is left running when a test fails half way.
#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace skytrack::test {

class Process {
 public:
  // Starts argv[0] (a path) with the given arguments; output goes to <log_dir>/<name>.out/.err.
  // `env` entries ("K=V") are added to the inherited environment. Throws if it cannot start.
  Process(std::string name, std::vector<std::string> argv, const std::filesystem::path& log_dir,
          std::vector<std::string> env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] bool running();
  // Sends a signal (e.g. SIGINT, SIGUSR1) without waiting.
  void signal(int sig) const;
  // Waits for exit up to `timeout`; returns the exit code (128+signal when killed) or nullopt.
  [[nodiscard]] std::optional<int> wait(std::chrono::milliseconds timeout);
  // SIGTERM, wait up to `grace`, then SIGKILL; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds{3000});

  [[nodiscard]] std::string stdout_text() const;
  [[nodiscard]] std::string stderr_text() const;
  [[nodiscard]] const std::filesystem::path& stdout_path() const { return out_path_; }
  [[nodiscard]] const std::filesystem::path& stderr_path() const { return err_path_; }
  // Polls stdout+stderr until `needle` appears or `timeout` passes (the process may exit meanwhile).
  [[nodiscard]] bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout);

 private:
  std::string name_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::filesystem::path out_path_;
  std::filesystem::path err_path_;
};

// Runs a program to completion (with a timeout, killed after it) and returns its exit code and output.
struct RunResult {
  int exit_code = -1;
  bool timed_out = false;
  std::string out;
  std::string err;
};
[[nodiscard]] RunResult run(std::vector<std::string> argv, std::chrono::milliseconds timeout,
                            const std::string& stdin_text = {});

}  // namespace skytrack::test
