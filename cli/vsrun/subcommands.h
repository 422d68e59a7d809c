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
Subcommand add_report_command(CLI::App& parent);  // cli/vsrun/report.cpp
Subcommand add_compare_command(CLI::App& parent);  // cli/vsrun/compare.cpp

}  // namespace vs::cli
