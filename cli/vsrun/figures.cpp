#include "figures.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "results/results_dir.h"

namespace fs = std::filesystem;

namespace vs::cli {

FiguresDrawn draw_figures(const std::string& folder, bool quiet, const std::atomic<bool>* stop) {
  const char* env = std::getenv("VSPLOT");
  const std::string vsplot = std::string(VS_SOURCE_DIR) + "/cli/vsplot";
  const std::string python = std::string(VS_SOURCE_DIR) + "/.venv/bin/python";
  std::vector<std::string> argv;
  if (env && *env) {
    argv = {env, folder};
  } else if (fs::exists(vsplot) && fs::exists(python)) {
    argv = {python, vsplot, folder};
  } else {
    std::cerr << "vsrun: warning: figures skipped (vsplot or its Python environment not found; "
                 "run ./vs setup, or pass --no-plots)\n";
    return FiguresDrawn::kSkipped;
  }
  if (quiet) argv.push_back("-q");
  const pid_t pid = ::fork();
  if (pid < 0) {
    std::cerr << "vsrun: warning: figures skipped (cannot start vsplot: " << std::strerror(errno)
              << ")\n";
    return FiguresDrawn::kFailed;
  }
  if (pid == 0) {
    // Its own process group: vsrun decides when it stops (a Ctrl-C reaches vsrun, which stops
    // it), and the group is stopped with it.
    ::setpgid(0, 0);
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    ::execv(cargv[0], cargv.data());
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  int status = 0;
  bool interrupted = false;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || (r < 0 && errno != EINTR)) break;
    if (!interrupted && stop && stop->load()) {
      interrupted = true;
      ::kill(-pid, SIGTERM);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (interrupted) {
    std::string err;
    write_new_file((fs::path(folder) / "FIGURES_INCOMPLETE.txt").string(),
                   "The figures were interrupted: the results are complete, the figures are not.\n"
                   "Draw them again with: cli/vsplot " + folder + "\n",
                   &err);
    std::cerr << "vsrun: interrupted while drawing figures: " << folder
              << " has the complete results, not every figure (FIGURES_INCOMPLETE.txt)\n";
    return FiguresDrawn::kInterrupted;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "vsrun: warning: vsplot failed ("
              << (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                    : "signal " + std::to_string(WTERMSIG(status)))
              << "); the results are complete without figures\n";
    return FiguresDrawn::kFailed;
  }
  return FiguresDrawn::kDrawn;
}

}  // namespace vs::cli
