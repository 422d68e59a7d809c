// vsrun merge results/<name>: the shards of one sweep -> the files an unsharded run writes.
//   exit 0 merged; 1 could not write; 2 shards missing, duplicated, foreign or inconsistent
//   (nothing written); 3 merged, but an expectation of the spec failed (as vsrun SPEC).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "expect_io.h"
#include "figures.h"
#include "results/journal.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "subcommands.h"
#include "sweep/merge.h"
#include "sweep/sweep.h"

namespace fs = std::filesystem;

namespace vs::cli {

namespace {

struct MergeArgs {
  std::string folder;
  bool force = false;
  bool no_plots = false;
  const std::atomic<bool>* stop = nullptr;
};

int run_merge(const MergeArgs& a) {
  // results/<name>: its last part is one study's name, never `.` or `..` (merge replaces the
  // folder it is given: given the results root or its parent, it would replace those).
  fs::path dest = fs::path(a.folder).lexically_normal();
  if (dest.filename().empty()) dest = dest.parent_path();
  const std::string base = dest.filename().string();
  if (base.empty() || base == "." || base == ".." || base[0] == '.') {
    std::cerr << "vsrun: merge " << a.folder << ": not a study's results folder "
              << "(expected results/<name>)\n";
    return 2;
  }
  // The study's lock, as vsrun SPEC takes it: no run of the same study while merging.
  StudyLock lock;
  std::string lock_err;
  if (!lock.acquire(dest.has_parent_path() ? dest.parent_path().string() : ".", base, &lock_err)) {
    std::cerr << "vsrun: " << lock_err << '\n';
    return 2;
  }
  // `--shard 1/1` (e.g. a one-task Slurm array) writes the unsharded files themselves: there is
  // nothing to merge, and that is not an error.
  std::error_code ec;
  if (!fs::exists(fs::path(a.folder) / "shards", ec) && fs::exists(fs::path(a.folder) / "manifest.json", ec)) {
    std::string text, why;
    Manifest m;
    if (read_regular_file((fs::path(a.folder) / "manifest.json").string(), &text, &why) &&
        read_manifest(text, a.folder + "/manifest.json", &m, &why) && !m.shard) {
      std::cout << a.folder << ": an unsharded run (1 shard), nothing to merge\n";
      return 0;
    }
  }
  MergedFiles files;
  std::string err;
  if (!merge_shards(a.folder, &files, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return 2;
  }
  // Expectations are judged on the whole grid, as after an unsharded run (run.cpp).
  std::vector<spec::Verdict> verdicts;
  if (!files.spec.servo().expect.empty()) {
    const SweepPlan plan = make_plan(files.spec);
    verdicts = spec::evaluate(files.spec.servo().expect, episode_rows(plan, &files.results));
    files.contents.emplace_back("expectations.csv", expectations_csv(files.spec.servo().expect, verdicts));
  }
  if (!write_merged(a.folder, files, a.force, &err)) {
    std::cerr << "vsrun: merge: " << err << '\n';
    // An existing merge without --force is a usage error; anything else failed to write.
    return err.find("--force") != std::string::npos ? 2 : 1;
  }
  std::cout << files.name << ": merged " << files.shards << " shards, " << files.episodes
            << " episodes -> " << a.folder << "\n";
  const int failed = report_verdicts(files.name, verdicts);
  std::cout.flush();
  if (!a.no_plots && draw_figures(a.folder, false, a.stop) == FiguresDrawn::kInterrupted) return 130;
  return failed ? 3 : 0;
}

}  // namespace

Subcommand add_merge_command(CLI::App& parent, const std::atomic<bool>* stop) {
  auto args = std::make_shared<MergeArgs>();
  args->stop = stop;
  CLI::App* app = parent.add_subcommand(
      "merge", "merge the shards in RESULTS/shards/K-of-N/ into RESULTS/ (as an unsharded run)");
  app->add_option("results", args->folder, "the sweep's results folder, e.g. results/<name>")
      ->required()
      ->check(CLI::ExistingDirectory);
  app->add_flag("--force", args->force, "replace merged results already there");
  app->add_flag("--no-plots", args->no_plots, "do not draw figures with vsplot");
  return {app, [args] { return run_merge(*args); }};
}

}  // namespace vs::cli
