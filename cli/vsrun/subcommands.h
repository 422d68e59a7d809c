// vsrun's scale-out subcommands: `vsrun merge` (cli/vsrun/merge.cpp) and `vsrun slurm`
// (cli/vsrun/slurm.cpp). Each registers itself on the main app and runs if it was parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>

namespace vs::cli {

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  // the exit code: 0 done, 1 failed, 2 usage/consistency error
};

Subcommand add_merge_command(CLI::App& parent, const std::atomic<bool>* stop);  // SIGINT/SIGTERM
Subcommand add_slurm_command(CLI::App& parent);
// The commands that read results folders stop on SIGINT/SIGTERM (`stop`) within half a second,
// exit 130, nothing written.
Subcommand add_report_command(CLI::App& parent, const std::atomic<bool>* stop);   // report.cpp
Subcommand add_compare_command(CLI::App& parent, const std::atomic<bool>* stop);  // compare.cpp
Subcommand add_suite_command(CLI::App& parent, const std::atomic<bool>* stop);  // suite.cpp

}  // namespace vs::cli
