// The programs vsrun starts (vsplot and the comparison figure's drawer, sbatch and scancel):
// always with an argument vector (posix_spawn), never through a shell, so that no folder
// name, path or option value is ever read as a command.
#pragma once

#include <atomic>
#include <chrono>
#include <string>
#include <vector>

namespace vs::cli {

struct ChildOptions {
  bool search_path = false;             // argv[0] is looked up on PATH (else it is a path)
  std::vector<std::string> set_env;     // "NAME=value": set in the child's environment
  std::string* stdout_text = nullptr;   // the child's stdout, captured (else vsrun's own)
  // When set (SIGINT, SIGTERM) the child's process group gets SIGTERM, and SIGKILL if it is
  // still there `grace` later: vsrun stops within the half second it promises.
  const std::atomic<bool>* stop = nullptr;
  std::chrono::milliseconds grace{300};
};

struct ChildStatus {
  enum class Kind { kExited, kSignalled, kNotStarted, kStopped };
  Kind kind = Kind::kNotStarted;
  int code = 0;        // the exit status (kExited) or the signal (kSignalled)
  std::string error;   // kNotStarted: why it could not start
  bool ok() const { return kind == Kind::kExited && code == 0; }
  std::string text() const;  // "exit 3", "signal 9", "not started: ...", "stopped"
};

// Runs argv[0] with the arguments argv[1..] in a process group of its own (a Ctrl-C reaches
// vsrun, which decides when it stops) and waits for it.
ChildStatus run_child(const std::vector<std::string>& argv, const ChildOptions& options);

}  // namespace vs::cli
