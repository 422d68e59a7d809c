// vsrun merge results/<name>: the shards of one sweep -> the files an unsharded run writes.
//   exit 0 merged; 1 could not write; 2 shards missing, duplicated, foreign or inconsistent
//   (nothing written); 3 merged, but an expectation of the spec failed (as vsrun SPEC);
//   130/143 interrupted (nothing written, or the results and not every figure).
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
#include "results/file_io.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "subcommands.h"
#include "sweep/merge.h"
#include "sweep/shard_lock.h"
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

bool stopped(const MergeArgs& a) { return a.stop && a.stop->load(); }

// results/<name> as the kernel resolves it (its parent by realpath: `P/L/../name` with L a link
// is L's target's sibling, the folder whose shards are read), or "" after saying why not.
std::string merge_destination(const MergeArgs& a) {
  std::string dest, err;
  if (!resolve_parent(a.folder, &dest, &err)) {
    std::cerr << "vsrun: merge " << a.folder << ": " << err << '\n';
    return "";
  }
  // Its last part is one study's name, never hidden (merge replaces the folder it is given).
  if (fs::path(dest).filename().string()[0] == '.') {
    std::cerr << "vsrun: merge " << a.folder << ": not a study's results folder "
              << "(expected results/<name>)\n";
    return "";
  }
  return dest;
}

// `--shard 1/1` (e.g. a one-task Slurm array) writes the unsharded files themselves: there is
// nothing to merge, and that is not an error.
bool unsharded_run(const std::string& dest) {
  std::error_code ec;
  if (fs::exists(fs::symlink_status(fs::path(dest) / "shards", ec))) return false;
  std::string text, why;
  Manifest m;
  const std::string manifest = (fs::path(dest) / "manifest.json").string();
  return read_regular_file(manifest, &text, &why, kMaxResultsMetadataBytes) &&
         read_manifest(text, manifest, &m, &why) && !m.shard;
}

int run_merge(const MergeArgs& a) {
  const std::string dest = merge_destination(a);
  if (dest.empty()) return 2;
  const fs::path d(dest);
  // The study's lock, as a whole run takes it: no run of the study or of a shard while merging.
  SweepLock lock;
  std::string err;
  if (const SweepLock::Result r =
          lock.acquire(d.parent_path().string(), d.filename().string(), Shard{}, &err);
      r != SweepLock::Result::kHeld) {
    std::cerr << "vsrun: " << err << '\n';
    return r == SweepLock::Result::kFailed ? 1 : 2;
  }
  if (unsharded_run(dest)) {
    std::cout << a.folder << ": an unsharded run (1 shard), nothing to merge\n";
    return 0;
  }
  MergedFiles files;
  if (!merge_shards(dest, &files, &err, a.stop)) {
    std::cerr << "vsrun: " << err << '\n';
    return stopped(a) ? 130 : 2;
  }
  // Expectations are judged on the whole grid, as after an unsharded run (run.cpp).
  std::vector<spec::Verdict> verdicts;
  if (!files.spec.servo().expect.empty()) {
    const SweepPlan plan = make_plan(files.spec);
    verdicts = spec::evaluate(files.spec.servo().expect, episode_rows(plan, &files.results));
    files.contents.emplace_back("expectations.csv", expectations_csv(files.spec.servo().expect, verdicts));
  }
  if (stopped(a)) {
    std::cerr << "vsrun: merge " << a.folder << ": interrupted, nothing written\n";
    return 130;
  }
  if (!write_merged(dest, files, a.force, &err)) {
    std::cerr << "vsrun: merge: " << err << '\n';
    // An existing merge without --force is a usage error; anything else failed to write.
    return err.find("--force") != std::string::npos ? 2 : 1;
  }
  std::cout << files.name << ": merged " << files.shards << " shards, " << files.episodes
            << " episodes -> " << dest << "\n";
  const int failed = report_verdicts(files.name, verdicts);
  std::cout.flush();
  if (!a.no_plots && draw_figures(dest, false, a.stop) == FiguresDrawn::kInterrupted) return 130;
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
