// Live telemetry of a sweep over LCM (docs/TELEMETRY.md). The sweep and the episode loop know
// nothing of LCM: this is a SweepObserver that hands out EpisodeObservers for the episodes that
// stream per-iteration state. Worker threads only copy fixed-size records into bounded queues
// (dropped when full); one publisher thread encodes and sends them, so the network never blocks
// or fails a sweep.
//
// Channels (each prefixed with channel_prefix):
//   VS_SWEEP     vsbench.sweep_t     at the start and at the end of the sweep
//   VS_EPISODES  vsbench.episodes_t  the finished episodes (episodes.csv rows), in batches of
//                                    up to 128, when a batch is full or every 20 ms
//   VS_PROGRESS  vsbench.progress_t  at most ~10 Hz while episodes finish, and once at the end
//   VS_STATE     vsbench.state_t     every iteration of the streamed episodes
#pragma once

#include <memory>
#include <string>

#include "spec/spec.h"
#include "sweep/sweep_observer.h"

namespace vs::telemetry {

// The defaults are the spec's telemetry: section's (spec::TelemetrySpec), so each exists once.
struct TelemetryConfig {
  // Which episodes stream VS_STATE: those the spec records, every Nth episode (id % every_n
  // == 0), or none.
  enum class StateMode { recorded, every_n, none };
  // The spec's word for it; words other than recorded | every_n | none (which the spec
  // validation refuses) are `recorded`.
  static StateMode state_mode(const std::string& word) {
    return word == "every_n" ? StateMode::every_n
           : word == "none"  ? StateMode::none
                             : StateMode::recorded;
  }

  bool enabled = spec::TelemetrySpec{}.enabled;
  std::string url = spec::TelemetrySpec{}.url;  // ttl=0: nothing leaves the host
  std::string channel_prefix = spec::TelemetrySpec{}.channel_prefix;  // <prefix>VS_STATE, ...
  StateMode state = state_mode(spec::TelemetrySpec{}.state);
  int every_n = spec::TelemetrySpec{}.every_n;
  // Average cap on VS_STATE messages per second. Episodes are streamed whole or not at all:
  // a selected episode starts streaming only while the budget is positive (it may then run it
  // into debt by its own length), otherwise it is skipped and counted (progress_t). The burst
  // is two seconds of budget. <= 0: no limit.
  double max_state_rate_hz = spec::TelemetrySpec{}.max_state_rate_hz;
};

// The spec's telemetry: section.
inline TelemetryConfig config_from_spec(const spec::TelemetrySpec& s) {
  TelemetryConfig c;
  c.enabled = s.enabled;
  c.url = s.url;
  c.channel_prefix = s.channel_prefix;
  c.state = TelemetryConfig::state_mode(s.state);
  c.every_n = s.every_n;
  c.max_state_rate_hz = s.max_state_rate_hz;
  return c;
}

// The ttl= of an LCM URL's options ("" without one, which LCM takes as 0; of several, one that
// is not "0" if any is): whether telemetry may leave the machine.
inline std::string url_ttl(const std::string& url) {
  std::string ttl;
  const std::size_t q = url.find('?');
  for (std::size_t begin = q; begin != std::string::npos && begin < url.size();) {
    const std::size_t end = url.find('&', begin + 1);
    const std::string option = url.substr(begin + 1, end == std::string::npos ? end : end - begin - 1);
    if (option.rfind("ttl=", 0) == 0 && (ttl.empty() || ttl == "0")) ttl = option.substr(4);
    begin = end;
  }
  return ttl;
}

// Channel names for a prefix.
struct TelemetryChannels {
  std::string state, episode, progress, sweep;
  explicit TelemetryChannels(const std::string& prefix)
      : state(prefix + "VS_STATE"), episode(prefix + "VS_EPISODES"),
        progress(prefix + "VS_PROGRESS"), sweep(prefix + "VS_SWEEP") {}
};

// A working LCM publisher, or (telemetry disabled, or LCM cannot start) an observer that does
// nothing. When LCM cannot start, *warning (if given) is set to one line saying why and how to
// fix it (e.g. the multicast route); otherwise it is cleared. Never throws for network trouble.
std::unique_ptr<SweepObserver> make_lcm_telemetry(const TelemetryConfig& config,
                                                  std::string* warning);

}  // namespace vs::telemetry

namespace vs {
using telemetry::TelemetryConfig;
using telemetry::make_lcm_telemetry;
}  // namespace vs
