// What a sweep reports while it runs: the edge through which telemetry and progress bars see
// it. Called from worker threads; implementations must be thread-safe and cheap.
#pragma once

#include <cstdint>
#include <string>

#include "episode/episode.h"

namespace vs {

struct SweepInfo {
  std::string name;          // spec name
  std::string sha256;        // of the resolved spec
  std::int64_t total = 0;    // episodes in this run
  int threads = 1;
};

class SweepObserver {
 public:
  virtual ~SweepObserver() = default;
  virtual void on_sweep_start(const SweepInfo&) {}
  // An episode observer for the episode about to run on this thread, or nullptr. Lets an
  // observer stream per-iteration state for selected episodes only.
  virtual EpisodeObserver* episode_observer(const Episode&) { return nullptr; }
  // After each episode, with the number done so far (any thread).
  virtual void on_episode_done(const Episode&, const EpisodeResult&, std::int64_t /*done*/) {}
  virtual void on_sweep_end(std::int64_t done, double wall_s, bool interrupted) {
    (void)done; (void)wall_s; (void)interrupted;
  }
};

}  // namespace vs
