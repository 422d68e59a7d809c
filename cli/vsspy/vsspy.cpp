// vsspy: watches a sweep's telemetry (docs/TELEMETRY.md): a progress bar with done/total and
// ETA, the episode being streamed with its mean pixel error and its error curve so far (a
// sparkline), the outcomes per controller, and what was dropped on the way.
//   vsspy [--url URL] [--prefix P] [--count N] [--timeout S] [--plain]
//   vsspy --log FILE            (an lcm-logger file, path or file:///path)
// Redraws in place on a terminal, prints plain lines otherwise. Exits when the sweep ends,
// after N messages, at the end of the log, or after S seconds; then prints the totals.
// Exit codes: 0 sweep ended / count reached / log read; 1 LCM or log error; 2 usage;
// 124 timeout before the sweep ended.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "episode/outcome.h"
#include "spec/spec.h"
#include "vsbench/episode_t.hpp"
#include "vsbench/episodes_t.hpp"
#include "vsbench/progress_t.hpp"
#include "vsbench/state_t.hpp"
#include "vsbench/sweep_t.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

using Counts = std::vector<std::int64_t>;  // per outcome, in the order of core/episode/outcome.h

std::string fmt_duration(double s) {
  if (s < 0 || !std::isfinite(s)) return "?";
  char b[32];
  if (s < 60) std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  return b;
}

class Spy {
 public:
  Spy(const std::string& prefix, bool tty) : prefix_(prefix), tty_(tty) {
    for (int o = 0; o < vs::kNumOutcomes; ++o) outcomes_.push_back(vs::outcome_name(vs::Outcome(o)));
  }

  // One raw message; returns true if it is ours.
  bool handle(const std::string& channel, const void* data, int size) {
    if (channel == prefix_ + "VS_SWEEP") {
      vsbench::sweep_t m;
      if (m.decode(data, 0, size) < 0) return bad();
      on_sweep(m);
    } else if (channel == prefix_ + "VS_PROGRESS") {
      vsbench::progress_t m;
      if (m.decode(data, 0, size) < 0) return bad();
      on_progress(m);
    } else if (channel == prefix_ + "VS_EPISODES") {
      vsbench::episodes_t m;
      if (m.decode(data, 0, size) < 0) return bad();
      on_batch(m);
    } else if (channel == prefix_ + "VS_STATE") {
      vsbench::state_t m;
      if (m.decode(data, 0, size) < 0) return bad();
      on_state(m);
    } else {
      return false;
    }
    ++messages_;
    return true;
  }

  bool ended() const { return ended_; }
  std::int64_t messages() const { return messages_; }

  // Redraws the live view (terminal: in place, at most 10 Hz; plain: nothing, lines are
  // printed as events arrive).
  void draw(bool force = false) {
    if (!tty_) return;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    std::ostringstream o;
    o << header() << "\n" << bar_line() << "\n" << state_line() << "\n" << curve_line() << "\n"
      << dropped_line() << "\n";
    for (const auto& line : table_lines()) o << line << "\n";
    const std::string text = o.str();
    // Move up over the previous frame and clear to the end of the screen.
    if (drawn_lines_ > 0) std::printf("\x1b[%dF\x1b[J", drawn_lines_);
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
    drawn_lines_ = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  }

  void print_totals(const char* why) {
    draw(true);
    std::printf("vsspy: %s\n", why);
    if (!tty_) {
      for (const auto& line : table_lines()) std::printf("%s\n", line.c_str());
    }
    if (!tty_) std::printf("%s\n", dropped_line().c_str());
    std::printf("totals: done=%lld total=%lld episodes=%lld batches=%lld states=%lld "
                "progress=%lld sweep_start=%lld sweep_end=%lld undecodable=%lld\n",
                (long long)done_, (long long)total_, (long long)n_episode_, (long long)n_batch_,
                (long long)n_state_, (long long)n_progress_, (long long)n_start_, (long long)n_end_,
                (long long)n_bad_);
    std::fflush(stdout);
  }

 private:
  bool bad() {
    ++n_bad_;
    return true;
  }

  void plain(const std::string& line) {
    if (tty_) return;
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }

  void on_sweep(const vsbench::sweep_t& m) {
    if (m.event == vsbench::sweep_t::START) {
      ++n_start_;
      if (m.sweep_id != sweep_id_) reset();
      sweep_id_ = m.sweep_id;
      name_ = m.name;
      total_ = m.total;
      threads_ = m.threads;
      plain("sweep start: " + m.name + " total=" + std::to_string(m.total) +
            " threads=" + std::to_string(m.threads) + " sha256=" + m.sha256.substr(0, 12));
    } else if (m.event == vsbench::sweep_t::END) {
      ++n_end_;
      ended_ = true;
      done_ = std::max<std::int64_t>(done_, m.done);
      wall_s_ = m.wall_s;
      interrupted_ = m.interrupted;
      std::ostringstream o;
      o << "sweep end: " << m.name << " done=" << m.done << " wall=" << fmt_duration(m.wall_s)
        << (m.interrupted ? " (interrupted)" : "");
      plain(o.str());
    }
  }

  void on_progress(const vsbench::progress_t& m) {
    ++n_progress_;
    sweep_id_ = m.sweep_id;
    done_ = std::max(done_, m.done);
    total_ = m.total;
    elapsed_s_ = m.elapsed_s;
    eta_s_ = m.eta_s;
    rate_ = m.episodes_per_s;
    publisher_dropped_ = m.messages_dropped;
    not_streamed_ = m.episodes_not_streamed;
    if (m.num_outcomes == vs::kNumOutcomes) {
      // The publisher's tallies are complete even if we missed VS_EPISODE messages.
      progress_tally_.clear();
      for (int c = 0; c < m.num_controllers; ++c)
        progress_tally_.emplace_back(m.controllers[c], m.controller_outcome_counts[c]);
    }
    plain(bar_line());
  }

  void on_batch(const vsbench::episodes_t& m) {
    ++n_batch_;
    // Batches are numbered and carry the running row count: what we have not seen of it was
    // lost between the publisher and us.
    episodes_sent_ = std::max(episodes_sent_, m.episodes_sent);
    sweep_rows_ += m.num_episodes;
    for (const auto& e : m.episodes) on_episode(e);
  }

  // What the sweep sent that we never saw (network), what the publisher dropped itself
  // (queue full: progress_t.messages_dropped), and the episodes the state rate limit skipped.
  std::int64_t lost() const { return std::max<std::int64_t>(0, episodes_sent_ - sweep_rows_); }
  std::string dropped_line() const {
    char b[256];
    std::snprintf(b, sizeof b,
                  "dropped: %lld episodes lost on the network, %lld messages dropped by the "
                  "publisher, %lld episodes not streamed (rate limit)",
                  (long long)lost(), (long long)publisher_dropped_, (long long)not_streamed_);
    return b;
  }

  void on_episode(const vsbench::episode_t& m) {
    ++n_episode_;
    done_ = std::max(done_, m.done);
    vs::Outcome o;
    if (vs::parse_outcome(m.outcome, &o)) {
      auto& c = episode_tally_[m.controller];
      if (c.empty()) {
        c.assign(vs::kNumOutcomes, 0);
        controller_order_.push_back(m.controller);
      }
      ++c[static_cast<int>(o)];
    }
    if (m.recorded) {
      std::ostringstream s;
      s << "episode #" << m.episode_id << " " << m.controller << " " << m.task << " "
        << m.magnitude << " " << m.depth << " sigma=" << m.sigma_px << " trial=" << m.trial
        << ": " << m.outcome << " after " << m.iterations << " iterations, error "
        << m.final_error_px << " px";
      plain(s.str());
    }
  }

  void on_state(const vsbench::state_t& m) {
    ++n_state_;
    const bool new_episode = !have_state_ || m.episode_id != state_.episode_id;
    if (new_episode) curve_.clear();
    curve_.push_back(m.mean_error_px);
    state_ = m;
    have_state_ = true;
    if (new_episode || m.last) plain(state_line());
    if (m.last) plain(curve_line());
  }

  void reset() {
    done_ = total_ = 0;
    progress_tally_.clear();
    episode_tally_.clear();
    controller_order_.clear();
    have_state_ = false;
    curve_.clear();
    ended_ = false;
    sweep_rows_ = episodes_sent_ = publisher_dropped_ = not_streamed_ = 0;
  }

  std::string header() const {
    std::ostringstream o;
    o << "vsspy  " << (name_.empty() ? std::string("(sweep start not seen)") : name_);
    if (threads_) o << "  " << threads_ << " threads";
    o << "  [" << prefix_ << "VS_*]";
    return o.str();
  }

  std::string bar_line() const {
    constexpr int kWidth = 30;
    const double f = total_ > 0 ? std::clamp(double(done_) / double(total_), 0.0, 1.0) : 0.0;
    const int fill = static_cast<int>(std::lround(f * kWidth));
    char b[256];
    std::snprintf(b, sizeof b, "[%s%s] %lld/%lld %5.1f%%  elapsed %s  ETA %s  %.1f ep/s",
                  std::string(fill, '#').c_str(), std::string(kWidth - fill, '.').c_str(),
                  (long long)done_, (long long)total_, 100.0 * f,
                  fmt_duration(ended_ ? wall_s_ : elapsed_s_).c_str(),
                  ended_ ? "done" : fmt_duration(eta_s_).c_str(), rate_);
    return b;
  }

  std::string state_line() const {
    if (!have_state_) return "streaming: (no VS_STATE yet)";
    char b[512];
    std::snprintf(b, sizeof b,
                  "streaming: #%lld %s %s %g %s sigma=%g trial=%d  iteration %d  mean error "
                  "%.3f px%s",
                  (long long)state_.episode_id, state_.controller.c_str(), state_.task.c_str(),
                  state_.magnitude, state_.depth.c_str(), state_.sigma_px, state_.trial,
                  state_.iteration, state_.mean_error_px, state_.last ? "  (halted)" : "");
    return b;
  }

  // The streamed episode's mean pixel error per iteration so far, as a sparkline on a log
  // scale (servo errors fall by decades), resampled to at most kWidth columns over the whole
  // episode.
  std::string curve_line() const {
    if (curve_.empty()) return "error: (no VS_STATE yet)";
    constexpr int kWidth = 60;
    static const char* kBars[] = {"\u2581", "\u2582", "\u2583", "\u2584",
                                  "\u2585", "\u2586", "\u2587", "\u2588"};
    const int n = static_cast<int>(curve_.size());
    const int w = std::min(n, kWidth);
    auto lg = [](double e) { return std::log10(std::max(e, 1e-6)); };
    double lo = lg(curve_[0]), hi = lo;
    for (double e : curve_) {
      lo = std::min(lo, lg(e));
      hi = std::max(hi, lg(e));
    }
    std::string bars;
    for (int c = 0; c < w; ++c) {
      const double e = curve_[static_cast<std::size_t>(c) * (n - 1) / std::max(w - 1, 1)];
      const double f = hi > lo ? (lg(e) - lo) / (hi - lo) : 0.0;
      bars += kBars[std::clamp(static_cast<int>(std::lround(f * 7)), 0, 7)];
    }
    char b[160];
    std::snprintf(b, sizeof b, " %.3g -> %.3g px over %d iterations (log scale)", curve_.front(),
                  curve_.back(), n - 1);
    return "error: " + bars + b;
  }

  // Outcome counts per controller: the publisher's (VS_PROGRESS) when we have them, else
  // what we counted from VS_EPISODE. Only the outcomes that occurred get a column.
  std::vector<std::string> table_lines() const {
    std::vector<std::pair<std::string, Counts>> rows = progress_tally_;
    if (rows.empty())
      for (const auto& c : controller_order_) rows.emplace_back(c, episode_tally_.at(c));
    std::vector<std::string> out;
    if (rows.empty()) return out;
    Counts all(vs::kNumOutcomes, 0);
    for (const auto& r : rows)
      for (int o = 0; o < vs::kNumOutcomes; ++o) all[o] += r.second[o];
    std::vector<int> cols;
    for (int o = 0; o < vs::kNumOutcomes; ++o)
      if (all[o] > 0) cols.push_back(o);
    char b[64];
    std::string h;
    std::snprintf(b, sizeof b, "%-12s", "controller");
    h = b;
    for (int o : cols) {
      std::snprintf(b, sizeof b, " %12s", outcomes_[o].c_str());
      h += b;
    }
    h += "      total  success";
    out.push_back(h);
    rows.emplace_back("all", all);
    for (const auto& [name, counts] : rows) {
      std::snprintf(b, sizeof b, "%-12s", name.c_str());
      std::string line = b;
      std::int64_t n = 0;
      for (int o = 0; o < vs::kNumOutcomes; ++o) n += counts[o];
      for (int o : cols) {
        std::snprintf(b, sizeof b, " %12lld", (long long)counts[o]);
        line += b;
      }
      const std::int64_t ok = counts[static_cast<int>(vs::Outcome::kConverged)] +
                              counts[static_cast<int>(vs::Outcome::kSteady)];
      std::snprintf(b, sizeof b, " %10lld  %6.1f%%", (long long)n, n ? 100.0 * ok / n : 0.0);
      line += b;
      out.push_back(line);
    }
    return out;
  }

  const std::string prefix_;
  const bool tty_;
  std::vector<std::string> outcomes_;

  std::int64_t sweep_id_ = 0;
  std::string name_;
  int threads_ = 0;
  std::int64_t done_ = 0, total_ = 0;
  double elapsed_s_ = 0, eta_s_ = -1, rate_ = 0, wall_s_ = 0;
  bool ended_ = false, interrupted_ = false;
  std::vector<std::pair<std::string, Counts>> progress_tally_;
  std::map<std::string, Counts> episode_tally_;
  std::vector<std::string> controller_order_;
  vsbench::state_t state_;
  bool have_state_ = false;
  std::vector<double> curve_;  // mean_error_px of the streamed episode, per iteration
  // This sweep's rows received, and what the publisher says it sent and dropped.
  std::int64_t sweep_rows_ = 0, episodes_sent_ = 0, publisher_dropped_ = 0, not_streamed_ = 0;

  std::int64_t messages_ = 0, n_episode_ = 0, n_batch_ = 0, n_state_ = 0, n_progress_ = 0, n_start_ = 0,
               n_end_ = 0, n_bad_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
  int drawn_lines_ = 0;
};

struct Receiver {
  Spy* spy;
  void on_message(const lcm::ReceiveBuffer* rb, const std::string& channel) {
    spy->handle(channel, rb->data, static_cast<int>(rb->data_size));
  }
};

struct Options {
  std::string url = vs::spec::kDefaultTelemetryUrl;
  std::string prefix;
  std::string log;
  std::int64_t count = 0;
  double timeout_s = 0;
  bool plain = false;
};

bool reached_count(const Spy& spy, std::int64_t count) { return count > 0 && spy.messages() >= count; }

// Replays an lcm-logger file as fast as it reads; the exit code.
int read_log(Spy& spy, const std::string& log, std::int64_t count) {
  // Read the log directly (not through the file:// provider, which replays in real time).
  std::string path = log;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  path = path.substr(0, path.find('?'));
  lcm::LogFile file(path, "r");
  if (!file.good()) {
    std::cerr << "vsspy: cannot read LCM log '" << path << "'\n";
    return 1;
  }
  while (const lcm::LogEvent* ev = file.readNextEvent()) {
    spy.handle(ev->channel, ev->data, ev->datalen);
    spy.draw();
    if (reached_count(spy, count)) {
      spy.print_totals("count reached");
      return 0;
    }
  }
  spy.print_totals(spy.ended() ? "sweep ended (log)" : "end of log");
  return 0;
}

// A large kernel receive buffer rides out the moments this process is not scheduled (LCM's
// recv_buf_size; the kernel caps it at net.core.rmem_max).
std::string with_receive_buffer(const std::string& url) {
  std::string listen_url = url;
  if (url.rfind("udpm://", 0) == 0 && url.find("recv_buf_size") == std::string::npos)
    listen_url += (url.find('?') == std::string::npos ? "?" : "&") + std::string("recv_buf_size=4194304");
  return listen_url;
}

// Listens on the network until the sweep ends, the count or the timeout is reached, or a
// signal stops it; the exit code.
int listen_live(Spy& spy, const Options& opt) {
  lcm::LCM lcm(with_receive_buffer(opt.url));
  if (!lcm.good()) {
    std::cerr << "vsspy: LCM cannot start on '" << opt.url
              << "' (for udpm:// on loopback: ip route replace 224.0.0.0/4 dev lo)\n";
    return 1;
  }
  Receiver rx{&spy};
  for (const char* ch : {"VS_SWEEP", "VS_PROGRESS", "VS_EPISODES", "VS_STATE"})
    lcm.subscribe(opt.prefix + ch, &Receiver::on_message, &rx);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.plain || !::isatty(STDOUT_FILENO)) {
    // Subscribed: a script (or a test) may start the sweep once it sees this line.
    std::printf("vsspy: listening on %s, channels %sVS_SWEEP|VS_PROGRESS|VS_EPISODES|VS_STATE\n",
                opt.url.c_str(), opt.prefix.c_str());
    std::fflush(stdout);
  }
  spy.draw(true);
  for (;;) {
    if (spy.ended()) {
      spy.print_totals("sweep ended");
      return 0;
    }
    if (reached_count(spy, opt.count)) {
      spy.print_totals("count reached");
      return 0;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.timeout_s > 0 && elapsed >= opt.timeout_s) {
      spy.print_totals("timeout");
      return 124;
    }
    if (g_stop) {
      spy.print_totals("interrupted");
      return 130;
    }
    // Handle everything that is waiting, redrawing at most 10 Hz.
    if (lcm.handleTimeout(50) < 0) {
      std::cerr << "vsspy: LCM receive error\n";
      return 1;
    }
    spy.draw();
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vsspy: live view of a vsbench sweep's LCM telemetry", "vsspy"};
  Options opt;
  app.add_option("--url", opt.url, "LCM URL to listen on")->capture_default_str();
  app.add_option("--prefix", opt.prefix, "channel prefix (channels <prefix>VS_STATE, ...)");
  app.add_option("--log", opt.log, "read an LCM log file (path or file:///path) instead of the network");
  app.add_option("--count", opt.count, "exit after N messages on our channels")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", opt.timeout_s, "exit after S seconds (exit code 124 if the sweep did not end)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--plain", opt.plain, "plain lines even on a terminal");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  Spy spy(opt.prefix, !opt.plain && ::isatty(STDOUT_FILENO));
  if (!opt.log.empty()) return read_log(spy, opt.log, opt.count);
  return listen_live(spy, opt);
}
