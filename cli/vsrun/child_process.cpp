#include "child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace vs::cli {

std::string ChildStatus::text() const {
  switch (kind) {
    case Kind::kExited: return "exit " + std::to_string(code);
    case Kind::kSignalled: return "signal " + std::to_string(code);
    case Kind::kNotStarted: return "not started: " + error;
    case Kind::kStopped: return "stopped";
  }
  return "?";
}

namespace {

// vsrun's environment with the `set` entries replacing those of the same name.
std::vector<std::string> environment_with(const std::vector<std::string>& set) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    const std::string name = entry.substr(0, entry.find('=') + 1);
    bool replaced = false;
    for (const std::string& s : set) replaced = replaced || s.rfind(name, 0) == 0;
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), set.begin(), set.end());
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> c;
  for (std::string& s : v) c.push_back(s.data());
  c.push_back(nullptr);
  return c;
}

// Reads what the pipe holds now (false at its end).
bool drain(int fd, std::string* out) {
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) {
      out->append(buf, static_cast<std::size_t>(n));
      continue;
    }
    return n < 0 && (errno == EAGAIN || errno == EINTR);
  }
}

// Waits for `pid`, stopping it as ChildOptions says; its stdout into `out` from `fd` (or -1).
ChildStatus wait_for(pid_t pid, int fd, const ChildOptions& o) {
  using Clock = std::chrono::steady_clock;
  bool stopping = false, killed = false;
  Clock::time_point term_at;
  int status = 0;
  for (;;) {
    struct pollfd p {fd, POLLIN, 0};
    ::poll(&p, fd >= 0 ? 1 : 0, 10);  // at most 10 ms between looks at the flag
    if (fd >= 0 && !drain(fd, o.stdout_text)) {
      ::close(fd);
      fd = -1;
    }
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) break;
    if (!stopping && o.stop && o.stop->load()) {
      stopping = true;
      term_at = Clock::now();
      ::kill(-pid, SIGTERM);
    }
    if (stopping && !killed && Clock::now() - term_at >= o.grace) {
      killed = true;
      ::kill(-pid, SIGKILL);
    }
  }
  if (fd >= 0) {
    drain(fd, o.stdout_text);
    ::close(fd);
  }
  ChildStatus s;
  if (stopping) s.kind = ChildStatus::Kind::kStopped;
  else if (WIFEXITED(status)) s = {ChildStatus::Kind::kExited, WEXITSTATUS(status), ""};
  else s = {ChildStatus::Kind::kSignalled, WIFSIGNALED(status) ? WTERMSIG(status) : 0, ""};
  return s;
}

}  // namespace

ChildStatus run_child(const std::vector<std::string>& argv, const ChildOptions& o) {
  ChildStatus s;
  if (argv.empty()) {
    s.error = "no program";
    return s;
  }
  std::vector<std::string> args = argv, env = environment_with(o.set_env);
  std::vector<char*> c_args = c_strings(args), c_env = c_strings(env);
  int fds[2] = {-1, -1};
  if (o.stdout_text) {
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      s.error = std::strerror(errno);
      return s;
    }
    ::fcntl(fds[0], F_SETFL, O_NONBLOCK);  // vsrun's end only: the child writes as usual
  }
  posix_spawnattr_t attr;
  posix_spawn_file_actions_t actions;
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  if (o.stdout_text) posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  pid_t pid = -1;
  const int rc = o.search_path
                     ? ::posix_spawnp(&pid, c_args[0], &actions, &attr, c_args.data(), c_env.data())
                     : ::posix_spawn(&pid, c_args[0], &actions, &attr, c_args.data(), c_env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (fds[1] >= 0) ::close(fds[1]);
  if (rc != 0) {
    if (fds[0] >= 0) ::close(fds[0]);
    s.error = std::string(argv[0]) + ": " + std::strerror(rc);
    return s;
  }
  return wait_for(pid, fds[0], o);
}

}  // namespace vs::cli
