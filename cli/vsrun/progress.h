// Sweep observers used by vsrun: a progress bar on stderr, and a fan-out to several observers.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <vector>

#include "sweep/sweep_observer.h"

namespace vs::cli {

class ProgressBar final : public SweepObserver {
 public:
  void on_sweep_start(const SweepInfo& info) override {
    total_ = info.total;
    name_ = info.name;
    t0_ = std::chrono::steady_clock::now();
  }
  void on_episode_done(const Episode&, const EpisodeResult&, std::int64_t done) override {
    const auto now = std::chrono::steady_clock::now();
    std::unique_lock<std::mutex> lock(mu_, std::try_to_lock);
    if (!lock.owns_lock()) return;  // another thread is drawing: skip, never wait
    if (done < total_ && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    draw(done, std::chrono::duration<double>(now - t0_).count());
  }
  void on_sweep_end(std::int64_t done, double wall_s, bool) override {
    std::lock_guard<std::mutex> lock(mu_);
    draw(done, wall_s);
    std::fputc('\n', stderr);
  }

 private:
  void draw(std::int64_t done, double elapsed) {
    const double frac = total_ > 0 ? static_cast<double>(done) / total_ : 1.0;
    const int width = 30, filled = static_cast<int>(frac * width);
    const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
    std::fprintf(stderr, "\r%s [%.*s%*s] %lld/%lld  %.1fs  ETA %.1fs   ", name_.c_str(), filled,
                 "##############################", width - filled, "",
                 static_cast<long long>(done), static_cast<long long>(total_), elapsed, eta);
    std::fflush(stderr);
  }
  std::mutex mu_;
  std::int64_t total_ = 0;
  std::string name_;
  std::chrono::steady_clock::time_point t0_, last_;
};

// Sends every call to each observer in turn; per-episode observers come from the first that
// offers one (telemetry), as only telemetry streams iterations.
class FanOut final : public SweepObserver {
 public:
  void add(SweepObserver* o) {
    if (o) list_.push_back(o);
  }
  void on_sweep_start(const SweepInfo& i) override {
    for (auto* o : list_) o->on_sweep_start(i);
  }
  EpisodeObserver* episode_observer(const Episode& e) override {
    for (auto* o : list_)
      if (auto* eo = o->episode_observer(e)) return eo;
    return nullptr;
  }
  void on_episode_done(const Episode& e, const EpisodeResult& r, std::int64_t d) override {
    for (auto* o : list_) o->on_episode_done(e, r, d);
  }
  void on_sweep_end(std::int64_t d, double w, bool i) override {
    for (auto* o : list_) o->on_sweep_end(d, w, i);
  }

 private:
  std::vector<SweepObserver*> list_;
};

}  // namespace vs::cli
