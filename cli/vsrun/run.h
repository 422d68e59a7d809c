// What vsrun does with specs: the edge between files and the core.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "sweep/shard.h"

namespace vs::cli {

struct RunArgs {
  std::string out_root = "results";
  int threads = 1;
  bool force = false;
  bool quiet = false;
  bool progress = false;
  bool no_plots = false;
  bool no_telemetry = false;
  bool resume = false;
  bool no_external = false;  // --no-external: refuse specs with plugin: or python: entries
  std::string lcm_log;  // --lcm-log: telemetry into this LCM log file instead of the network
  std::string lcm_url;  // --lcm-url: in place of the spec's telemetry.url (any TTL, warned)
  Shard shard;  // 1/1 = the whole grid
  std::vector<std::string> overrides;
  const std::atomic<bool>* stop = nullptr;
};

int validate_specs(const std::vector<std::string>& paths, const RunArgs& args);
// validate_specs without its "ok" lines: every error on stderr; true when all specs are good.
bool check_specs(const std::vector<std::string>& paths, const RunArgs& args);
int run_specs(const std::vector<std::string>& paths, const RunArgs& args);

}  // namespace vs::cli
