#include "figures.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include "child_process.h"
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
  ChildOptions options;
  options.stop = stop;
  const ChildStatus status = run_child(argv, options);
  const bool interrupted = status.kind == ChildStatus::Kind::kStopped;
  if (status.kind == ChildStatus::Kind::kNotStarted) {
    std::cerr << "vsrun: warning: figures skipped (cannot start vsplot: " << status.error << ")\n";
    return FiguresDrawn::kFailed;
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
  if (!status.ok()) {
    std::cerr << "vsrun: warning: vsplot failed (" << status.text()
              << "); the results are complete without figures\n";
    return FiguresDrawn::kFailed;
  }
  return FiguresDrawn::kDrawn;
}

}  // namespace vs::cli
