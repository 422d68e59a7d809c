// The LCM-free parts of the telemetry publisher, header-only so that they are unit-tested
// without LCM (tests/unit/telemetry_test.cpp): the bounded queue the worker threads push into,
// the VS_STATE budget, the choice of streamed episodes and the spec conversion.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "episode/episode.h"
#include "telemetry/lcm_telemetry.h"

namespace vs::telemetry {

// A fixed-capacity FIFO shared by many producers and one consumer. Slots are allocated once;
// try_push copy-assigns into a slot (no allocation for fixed-size T) and refuses when full, so
// a producer never waits for the consumer, only for the few nanoseconds of the lock.
template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(std::size_t capacity) : slots_(std::max<std::size_t>(capacity, 1)) {}

  bool try_push(const T& item) {
    std::lock_guard<std::mutex> lock(mu_);
    if (size_ == slots_.size()) {
      ++dropped_;
      return false;
    }
    slots_[(head_ + size_) % slots_.size()] = item;
    ++size_;
    return true;
  }

  bool try_pop(T* out) {
    std::lock_guard<std::mutex> lock(mu_);
    if (size_ == 0) return false;
    *out = slots_[head_];
    head_ = (head_ + 1) % slots_.size();
    --size_;
    return true;
  }

  std::size_t size() const {
    std::lock_guard<std::mutex> lock(mu_);
    return size_;
  }
  std::size_t capacity() const { return slots_.size(); }
  // Items refused because the queue was full.
  std::int64_t dropped() const {
    std::lock_guard<std::mutex> lock(mu_);
    return dropped_;
  }

 private:
  mutable std::mutex mu_;
  std::vector<T> slots_;
  std::size_t head_ = 0, size_ = 0;
  std::int64_t dropped_ = 0;
};

// Token bucket for VS_STATE messages: refills at rate_hz up to `burst` tokens. An episode is
// admitted to stream while the balance is positive; each state queued spends one token and may
// take the balance negative (an admitted episode is never cut short), which holds later
// episodes back until it is repaid (the publisher charges an episode when it ends, from the
// worker thread). So the long-run average stays at rate_hz and every
// streamed episode arrives complete. rate_hz <= 0: no limit. Times in seconds (any epoch).
class StateBudget {
 public:
  StateBudget(double rate_hz, double burst, double now_s)
      : rate_hz_(rate_hz), burst_(std::max(burst, 1.0)), tokens_(burst_), last_s_(now_s) {}

  bool admit(double now_s) {
    if (rate_hz_ <= 0) return true;
    std::lock_guard<std::mutex> lock(mu_);
    refill(now_s);
    return tokens_ > 0;
  }
  void spend(double n, double now_s) {
    if (rate_hz_ <= 0) return;
    std::lock_guard<std::mutex> lock(mu_);
    refill(now_s);
    tokens_ -= n;
  }
  double tokens(double now_s) {
    std::lock_guard<std::mutex> lock(mu_);
    refill(now_s);
    return tokens_;
  }

 private:
  void refill(double now_s) {
    if (now_s > last_s_) {
      tokens_ = std::min(burst_, tokens_ + (now_s - last_s_) * rate_hz_);
      last_s_ = now_s;
    }
  }
  std::mutex mu_;
  double rate_hz_, burst_, tokens_, last_s_;
};

// Whether the configuration selects this episode for VS_STATE (before the budget).
inline bool selected_for_state(const TelemetryConfig& c, const Episode& ep) {
  switch (c.state) {
    case TelemetryConfig::StateMode::recorded: return ep.record;
    case TelemetryConfig::StateMode::every_n: return c.every_n > 0 && ep.id % c.every_n == 0;
    case TelemetryConfig::StateMode::none: return false;
  }
  return false;
}

// ETA in seconds from the mean rate so far; -1 while nothing is done.
inline double eta_s(std::int64_t done, std::int64_t total, double elapsed_s) {
  if (done <= 0 || elapsed_s <= 0) return -1;
  return elapsed_s / static_cast<double>(done) * static_cast<double>(std::max<std::int64_t>(total - done, 0));
}

}  // namespace vs::telemetry

