// vsrun: runs the sweeps of visual-servo benchmark specs and writes the results contract.
//   vsrun SPEC... [--out DIR] [--threads N] [--force] [--quiet] [--set key.path=value]...
//   vsrun validate SPEC...
//   vsrun merge RESULTS [--force]        (shards -> the files of an unsharded run)
//   vsrun slurm SPEC --tasks N [--submit] (a Slurm job array + a merge job)
//   vsrun report RESULTS_ROOT [-o FILE]   (ROOT/REPRODUCTION.md from expectations.csv files)
//   vsrun compare A B | A --controllers x,y (two laws, episode by episode)
//   vsrun suite NAME --law ENTRY...       (a named suite for your laws, a card per law)
// Exit codes: 0 done; 1 the run failed; 2 usage or spec error (nothing written);
// 3 done, but an expectation failed; 130 interrupted by SIGINT, 143 by SIGTERM (nothing
// written, or the results written and the figures not: FIGURES_INCOMPLETE.txt).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "python_laws.h"
#include "run.h"
#include "terminal_text.h"
#include "spec/spec.h"
#include "subcommands.h"

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}
// 130 after SIGINT, 143 after SIGTERM (128 + the signal, as a shell reports it).
int interrupted_exit(int rc) {
  return rc == 130 && g_signal.load() == SIGTERM ? 128 + SIGTERM : rc;
}

// The options of `vsrun SPEC...` as given: --lcm-url and --shard are checked once parsed.
struct RunOptionsText {
  std::vector<std::string> specs;
  std::string lcm_url, shard;
};

void add_run_options(CLI::App& app, vs::cli::RunArgs* args, RunOptionsText* text) {
  app.add_option("specs", text->specs, "spec files (YAML) to run")->check(CLI::ExistingFile);
  app.add_option("--out", args->out_root, "results root folder (results/<name>/ is written)")
      ->capture_default_str();
  app.add_option("--threads,-j", args->threads,
                 "worker threads (default: all cores; at most 4 a core, and 1024)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--force", args->force, "replace an existing results folder");
  app.add_flag("--quiet,-q", args->quiet, "no progress bar");
  app.add_flag("--no-plots", args->no_plots, "do not draw figures with vsplot");
  app.add_option("--set", args->overrides, "override a spec field: key.path=value (repeatable)");
  app.add_flag("--no-telemetry", args->no_telemetry, "do not publish LCM telemetry");
  app.add_option("--lcm-url", text->lcm_url,
                 std::string("LCM URL for telemetry (same as --set telemetry.url=...; default ") +
                     vs::spec::kDefaultTelemetryUrl + ")");
  app.add_option("--lcm-log", args->lcm_log,
                 "write telemetry to this LCM log file (created; an existing one only with --force)");
  app.add_flag("--no-external", args->no_external,
               "refuse specs that name plugin: or python: code (for specs from others)");
  app.add_flag("--resume", args->resume,
               "finish an interrupted run of the same spec (episodes already journaled are kept)");
  app.add_option("--shard", text->shard,
                 "run slice K of N of the grid (K/N, or 'slurm' for the job array's task)");
}

// At most 4 threads a core, and 1024 in all: beyond that a thread only adds its stack and
// switches, and a typo (--threads 40000) would end in a failed thread start.
int max_threads() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::min(1024, 4 * cores);
}

// --lcm-url, --threads and --shard checked; false (with the message) on a bad one. --lcm-url
// is the command line's own: unlike a spec's telemetry.url it may choose a TTL other than 0
// (warned about when the run starts), and it is not part of the resolved spec.
bool apply_run_options(const RunOptionsText& text, vs::cli::RunArgs* args) {
  if (!text.lcm_url.empty()) {
    if (text.lcm_url.rfind("udpm://", 0) != 0 && text.lcm_url.rfind("memq://", 0) != 0) {
      std::cerr << "vsrun: --lcm-url " << text.lcm_url << ": only udpm:// or memq:// (an LCM "
                << "log file is --lcm-log PATH)\n";
      return false;
    }
    args->lcm_url = text.lcm_url;
  }
  if (args->threads > max_threads()) {
    std::cerr << "vsrun: --threads " << args->threads << ": at most " << max_threads()
              << " (4 a core on this machine's " << std::thread::hardware_concurrency()
              << ", at most 1024)\n";
    return false;
  }
  std::string err;
  if (!text.shard.empty() && !vs::parse_shard(text.shard, &args->shard, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // Every message is escaped on its way out (terminal_text.h); restored before returning.
  vs::cli::EscapedOutput escaped_out(std::cout), escaped_err(std::cerr);
  CLI::App app{"vsbench: performance tests for visual servo control systems "
               "(Gans, Hutchinson & Corke, IJRR 2003)",
               "vsrun"};
  app.set_version_flag("--version", std::string("vsrun ") + VS_VERSION);
  app.require_subcommand(0, 1);

  vs::cli::RunArgs args;
  args.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  RunOptionsText run_text;
  add_run_options(app, &args, &run_text);

  auto* validate = app.add_subcommand("validate", "check specs without running them");
  std::vector<std::string> validate_specs;
  validate->add_option("specs", validate_specs, "spec files")->required()->check(CLI::ExistingFile);
  validate->add_option("--set", args.overrides, "override a spec field: key.path=value");
  validate->add_flag("--no-external", args.no_external,
                     "refuse specs that name plugin: or python: code (for specs from others)");

  const vs::cli::Subcommand merge_cmd = vs::cli::add_merge_command(app, &g_stop);
  const vs::cli::Subcommand slurm_cmd = vs::cli::add_slurm_command(app);
  const vs::cli::Subcommand report_cmd = vs::cli::add_report_command(app, &g_stop);
  const vs::cli::Subcommand compare_cmd = vs::cli::add_compare_command(app, &g_stop);
  const vs::cli::Subcommand suite_cmd = vs::cli::add_suite_command(app, &g_stop);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (!apply_run_options(run_text, &args)) return 2;
  // Interrupts are honoured anywhere (tuning, an episode, writing, figures): the flag is
  // checked by the sweep, every episode iteration and the gain tuning; a Python law that does
  // not return in time ends vsrun (python_laws.h). Installed before validate too, where a law
  // is imported and tried: the interpreter would otherwise take SIGINT for itself.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  args.stop = &g_stop;
  vs::cli::watch_python_interrupts(&g_stop, &g_signal);
  if (validate->parsed()) return interrupted_exit(vs::cli::validate_specs(validate_specs, args));
  if (merge_cmd.app->parsed()) return interrupted_exit(merge_cmd.run());
  if (slurm_cmd.app->parsed()) return slurm_cmd.run();
  if (report_cmd.app->parsed()) return interrupted_exit(report_cmd.run());
  if (compare_cmd.app->parsed()) return interrupted_exit(compare_cmd.run());
  if (suite_cmd.app->parsed()) return interrupted_exit(suite_cmd.run());
  if (run_text.specs.empty()) {
    std::cerr << "vsrun: no spec given (try vsrun --help)\n";
    return 2;
  }

  args.progress = !args.quiet && ::isatty(STDERR_FILENO);
  return interrupted_exit(vs::cli::run_specs(run_text.specs, args));
}
