// The LCM publisher (see lcm_telemetry.h). Threads: the sweep's workers call the observer
// methods and only copy fixed-size records into bounded queues; one publisher thread, owned
// here, turns them into LCM messages and sends them.
#include "telemetry/lcm_telemetry.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "telemetry/publisher_parts.h"
#include "vsbench/episode_t.hpp"
#include "vsbench/episodes_t.hpp"
#include "vsbench/progress_t.hpp"
#include "vsbench/state_t.hpp"
#include "vsbench/sweep_t.hpp"

namespace vs::telemetry {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t now_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch()).count();
}
double seconds(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// Names are copied into fixed buffers so that worker threads never allocate; registry and task
// names are far shorter (longer ones are cut, not overrun).
constexpr std::size_t kName = 40;
void copy_name(char (&dst)[kName], const std::string& src) {
  const std::size_t n = std::min(src.size(), kName - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

struct EpisodeId {
  std::int64_t id = 0;
  char controller[kName] = {};
  char task[kName] = {};
  double magnitude = 0;
  DepthMode depth = DepthMode::kTrue;
  double sigma_px = 0;
  int trial = 0;
  std::uint64_t seed = 0;
  bool record = false;

  void set(const Episode& ep) {
    id = ep.id;
    copy_name(controller, ep.controller);
    copy_name(task, ep.task);
    magnitude = ep.magnitude;
    depth = ep.depth;
    sigma_px = ep.sigma_px;
    trial = ep.trial;
    seed = ep.seed;
    record = ep.record;
  }
};

struct StateRecord {
  std::int64_t utime = 0;
  EpisodeId ep;
  int iteration = 0;
  bool last = false;
  // One column per point of the target (state_t's num_points).
  FeaturesN measured_px = Features::Zero(), true_px = Features::Zero(), goal_px = Features::Zero();
  double mean_error_px = 0;
  Twist twist;
  Pose T_goal_cam;
  int num_joints = 0;
  JointVector joints_rad = JointVector::Zero();
};

struct EpisodeRecord {
  std::int64_t utime = 0;
  EpisodeId ep;
  EpisodeResult result;
  std::int64_t done = 0;
};

// Telemetry off, or LCM could not start.
class NoTelemetry final : public SweepObserver {};


// Streams the episodes of one worker thread. The newest iteration is held back one step so
// that the final one can be marked `last` when the episode ends.
class StreamObserver final : public EpisodeObserver {
 public:
  StreamObserver(BoundedQueue<StateRecord>* queue, StateBudget* budget)
      : queue_(queue), budget_(budget) {}
  void on_start(const Episode& ep) override {
    id_.set(ep);
    have_pending_ = false;
    pushed_ = 0;
  }
  void on_iteration(const IterationState& st) override {
    if (have_pending_) pushed_ += queue_->try_push(pending_);
    pending_.utime = now_utime();
    pending_.ep = id_;
    pending_.iteration = st.iteration;
    pending_.last = false;
    pending_.measured_px = st.measured_px;
    pending_.true_px = st.true_px;
    pending_.goal_px = st.goal_px;
    pending_.mean_error_px = st.mean_error_px;
    pending_.twist = st.twist;
    pending_.T_goal_cam = st.T_goal_cam;
    pending_.num_joints = std::clamp(st.num_joints, 0, kMaxJoints);
    pending_.joints_rad = st.joints_rad;
    have_pending_ = true;
  }
  void on_end(const Episode&, const EpisodeResult&) override {
    if (have_pending_) {
      pending_.last = true;
      pushed_ += queue_->try_push(pending_);
    }
    have_pending_ = false;
    // Charged once per episode, here on the worker, so that the next admission sees the debt
    // at once (not only when the publisher thread gets round to sending).
    budget_->spend(static_cast<double>(pushed_), seconds(Clock::now()));
  }

 private:
  BoundedQueue<StateRecord>* queue_;
  StateBudget* budget_;
  std::int64_t pushed_ = 0;
  EpisodeId id_;
  StateRecord pending_;
  bool have_pending_ = false;
};

class LcmTelemetry final : public SweepObserver {
 public:
  LcmTelemetry(const TelemetryConfig& c, std::unique_ptr<lcm::LCM> lcm)
      : config_(c), channels_(c.channel_prefix), lcm_(std::move(lcm)),
        states_(kStateQueue), episodes_(kEpisodeQueue),
        budget_(c.max_state_rate_hz, 2.0 * c.max_state_rate_hz, seconds(Clock::now())),
        start_(Clock::now()) {
    std::random_device rd;
    sweep_id_ = static_cast<std::int64_t>(((static_cast<std::uint64_t>(rd()) << 32) ^ rd()) >> 1);
    for (int o = 0; o < kNumOutcomes; ++o) outcome_names_.push_back(outcome_name(static_cast<Outcome>(o)));
    thread_ = std::thread([this] { run(); });
  }

  ~LcmTelemetry() override { stop(); }

  void on_sweep_start(const SweepInfo& info) override {
    std::lock_guard<std::mutex> lock(mu_);
    info_ = info;
    start_ = Clock::now();
    start_pending_ = true;
    cv_.notify_one();
  }

  EpisodeObserver* episode_observer(const Episode& ep) override {
    if (!selected_for_state(config_, ep)) return nullptr;
    if (!budget_.admit(seconds(Clock::now()))) {
      not_streamed_.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    // One observer per worker thread, created on its first streamed episode.
    std::lock_guard<std::mutex> lock(observers_mu_);
    auto& obs = observers_[std::this_thread::get_id()];
    if (!obs) obs = std::make_unique<StreamObserver>(&states_, &budget_);
    return obs.get();
  }

  void on_episode_done(const Episode& ep, const EpisodeResult& r, std::int64_t done) override {
    EpisodeRecord rec;
    rec.utime = now_utime();
    rec.ep.set(ep);
    rec.result = r;
    rec.done = done;
    {
      std::lock_guard<std::mutex> lock(tally_mu_);
      done_ = std::max(done_, done);
      const int o = static_cast<int>(r.outcome);
      if (o >= 0 && o < kNumOutcomes) {
        ++outcome_counts_[o];
        std::size_t c = 0;
        while (c < controllers_.size() && controllers_[c].first != ep.controller) ++c;
        if (c == controllers_.size()) controllers_.emplace_back(ep.controller, Counts{});
        ++controllers_[c].second[o];
      }
    }
    episodes_.try_push(rec);
  }

  void on_sweep_end(std::int64_t done, double wall_s, bool interrupted) override {
    {
      std::lock_guard<std::mutex> lock(mu_);
      end_done_ = done;
      end_wall_s_ = wall_s;
      end_interrupted_ = interrupted;
      end_pending_ = true;
    }
    stop();
  }

 private:
  static constexpr std::size_t kStateQueue = 8192;    // > one episode of 1000 iterations x 8
  static constexpr std::size_t kEpisodeQueue = 16384;
  static constexpr int kBatchRows = 128;  // episodes_t rows: <= 128 x ~300 bytes, one datagram
  static constexpr auto kSendGap = std::chrono::microseconds(200);
  static constexpr auto kBatchGap = std::chrono::microseconds(1000);
  static constexpr auto kFlushLimit = std::chrono::milliseconds(500);
  using Counts = std::array<std::int64_t, kNumOutcomes>;

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stopping_ = true;
      cv_.notify_one();
    }
    if (thread_.joinable()) thread_.join();
  }

  // The publisher thread: wakes every 20 ms (workers never signal it, which would cost them a
  // system call), sends what is queued, and progress at most every 100 ms.
  void run() {
    auto last_progress = Clock::now() - std::chrono::seconds(1);
    std::int64_t last_progress_done = -1;
    for (;;) {
      bool stopping, start, end;
      {
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait_for(lock, std::chrono::milliseconds(20),
                     [this] { return stopping_ || start_pending_; });
        stopping = stopping_;
        start = start_pending_;
        start_pending_ = false;
        end = end_pending_ && stopping_;
      }
      if (start) publish_sweep(sweep_t_event::start);
      drain(std::chrono::milliseconds(50));
      const auto now = Clock::now();
      const std::int64_t done = current_done();
      if (done != last_progress_done && now - last_progress >= std::chrono::milliseconds(100)) {
        publish_progress();
        last_progress = now;
        last_progress_done = done;
      }
      if (stopping) {
        // The sweep is over: flush, but hold its end up by at most kFlushLimit.
        const auto until = Clock::now() + kFlushLimit;
        while (!drain(std::chrono::milliseconds(50)) && Clock::now() < until) {}
        publish_progress(true);
        if (end) publish_sweep(sweep_t_event::end);
        return;
      }
    }
  }

  enum class sweep_t_event { start, end };

  std::int64_t current_done() {
    std::lock_guard<std::mutex> lock(tally_mu_);
    return done_;
  }

  // Sends what is queued, alternating a batch of episodes and a state, for at most `slice` (so
  // that progress still goes out while the workers outpace the network). Returns true when both
  // queues are empty.
  bool drain(Clock::duration slice) {
    const auto until = Clock::now() + slice;
    for (;;) {
      bool any = false;
      if (fill_batch()) {
        pace(kBatchGap);
        lcm_->publish(channels_.episode, &batch_msg_);
        ++batches_sent_;
        any = true;
      }
      if (states_.try_pop(&st_rec_)) {
        pace(kSendGap);
        publish_state(st_rec_);
        ++states_sent_;
        any = true;
      }
      if (!any) return true;
      if (Clock::now() >= until) return false;
    }
  }

  // Moves up to kBatchRows queued episodes into batch_msg_ (its rows keep their strings'
  // capacity from one batch to the next). False when none are queued.
  bool fill_batch() {
    vsbench::episodes_t& m = batch_msg_;
    int n = 0;
    while (n < kBatchRows && episodes_.try_pop(&ep_rec_)) {
      if (static_cast<int>(m.episodes.size()) <= n) m.episodes.emplace_back();
      fill_episode(m.episodes[n], ep_rec_);
      ++n;
    }
    if (n == 0) return false;
    m.episodes.resize(n);
    m.num_episodes = n;
    episodes_sent_ += n;
    m.utime = now_utime();
    m.sweep_id = sweep_id_;
    m.batch = batches_sent_;
    m.episodes_sent = episodes_sent_;
    return true;
  }

  // LCM 1.3's UDP receivers (lcm-logger, lcm-spy, vsspy) lose messages that arrive back to
  // back: measured here, 200 messages sent without a pause arrive as about 70, and 5000 sent
  // one every ~100 us all arrive. So on udpm:// the publisher leaves a gap before each message
  // (this thread sleeps; the workers never do): kSendGap before a state, kBatchGap before a
  // batch of episodes (up to ~40 kB, which a receiver takes longer to read). Episodes go in
  // batches so that a sweep finishing 100,000 episodes a second needs ~800 messages a second,
  // not 100,000. A sweep outpacing even that fills the queue and drops episodes, counted in
  // progress_t; the tallies in progress_t stay complete.
  void pace(Clock::duration gap) {
    if (!paced_) return;
    const auto now = Clock::now();
    if (next_send_ > now) std::this_thread::sleep_until(next_send_);
    next_send_ = std::max(next_send_, now) + gap;
  }

  template <class Msg>
  static void fill_id(Msg& m, const EpisodeId& id) {
    m.episode_id = id.id;
    m.controller = id.controller;
    m.task = id.task;
    m.magnitude = id.magnitude;
    m.depth = depth_name(id.depth);
    m.sigma_px = id.sigma_px;
    m.trial = id.trial;
  }

  void publish_state(const StateRecord& r) {
    vsbench::state_t& m = state_msg_;  // reused: its vectors keep their capacity
    m.utime = r.utime;
    m.sweep_id = sweep_id_;
    fill_id(m, r.ep);
    m.iteration = r.iteration;
    m.last = r.last;
    m.num_points = static_cast<int>(r.measured_px.cols());
    auto put = [&m](std::vector<std::vector<double>>& dst, const FeaturesN& f) {
      dst.resize(m.num_points);
      for (int i = 0; i < m.num_points; ++i) dst[i].assign({f(0, i), f(1, i)});
    };
    put(m.measured_px, r.measured_px);
    put(m.true_px, r.true_px);
    put(m.goal_px, r.goal_px);
    m.mean_error_px = r.mean_error_px;
    for (int i = 0; i < 3; ++i) {
      m.v_m[i] = r.twist.v[i];
      m.w_rad[i] = r.twist.w[i];
      m.camera_t_m[i] = r.T_goal_cam.t[i];
      for (int j = 0; j < 3; ++j) m.camera_R[i][j] = r.T_goal_cam.R(i, j);
    }
    const Eigen::Vector3d tu = theta_u(r.T_goal_cam.R);
    for (int i = 0; i < 3; ++i) m.camera_theta_u_rad[i] = tu[i];
    m.num_joints = r.num_joints;
    m.joints_rad.assign(r.joints_rad.data(), r.joints_rad.data() + r.num_joints);
    lcm_->publish(channels_.state, &m);
  }

  void fill_episode(vsbench::episode_t& m, const EpisodeRecord& r) {
    m.utime = r.utime;
    m.sweep_id = sweep_id_;
    fill_id(m, r.ep);
    m.done = r.done;
    m.seed = static_cast<std::int64_t>(r.ep.seed);
    m.recorded = r.ep.record;
    m.outcome = outcome_name(r.result.outcome);
#define VS_METRIC(cxx_type, name, unit, accumulate, summary) m.name = r.result.name;
#include "episode/metric_table.inc"
#undef VS_METRIC
  }

  void publish_progress(bool final = false) {
    vsbench::progress_t m;
    m.utime = now_utime();
    m.sweep_id = sweep_id_;
    std::int64_t total;
    double elapsed;
    {
      std::lock_guard<std::mutex> lock(mu_);
      total = info_.total;
      // At the end, the sweep's own wall time (not counting our flush).
      elapsed = final && end_pending_ ? end_wall_s_
                                      : std::chrono::duration<double>(Clock::now() - start_).count();
    }
    {
      std::lock_guard<std::mutex> lock(tally_mu_);
      m.done = done_;
      m.outcome_counts.assign(outcome_counts_.begin(), outcome_counts_.end());
      for (const auto& [name, counts] : controllers_) {
        m.controllers.push_back(name);
        m.controller_outcome_counts.emplace_back(counts.begin(), counts.end());
      }
    }
    m.total = total;
    m.elapsed_s = elapsed;
    m.eta_s = eta_s(m.done, total, elapsed);
    m.episodes_per_s = elapsed > 0 ? static_cast<double>(m.done) / elapsed : 0.0;
    m.num_outcomes = kNumOutcomes;
    m.outcomes = outcome_names_;
    m.num_controllers = static_cast<std::int32_t>(m.controllers.size());
    m.states_sent = states_sent_;
    m.episodes_not_streamed = not_streamed_.load(std::memory_order_relaxed);
    m.messages_dropped = states_.dropped() + episodes_.dropped();
    // At the end, what the flush could not send in time is lost too.
    if (final) m.messages_dropped += static_cast<std::int64_t>(states_.size() + episodes_.size());
    lcm_->publish(channels_.progress, &m);
  }

  void publish_sweep(sweep_t_event e) {
    vsbench::sweep_t m;
    m.utime = now_utime();
    m.sweep_id = sweep_id_;
    // Unary + reads the constants (the generated class declares them without a definition).
    m.event = e == sweep_t_event::start ? +vsbench::sweep_t::START : +vsbench::sweep_t::END;
    {
      std::lock_guard<std::mutex> lock(mu_);
      m.name = info_.name;
      m.sha256 = info_.sha256;
      m.total = info_.total;
      m.threads = info_.threads;
      m.done = e == sweep_t_event::end ? end_done_ : 0;
      m.wall_s = e == sweep_t_event::end ? end_wall_s_ : 0.0;
      m.interrupted = e == sweep_t_event::end && end_interrupted_;
    }
    lcm_->publish(channels_.sweep, &m);
  }

  const TelemetryConfig config_;
  const TelemetryChannels channels_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::int64_t sweep_id_ = 0;
  std::vector<std::string> outcome_names_;

  BoundedQueue<StateRecord> states_;
  BoundedQueue<EpisodeRecord> episodes_;
  StateBudget budget_;
  std::atomic<std::int64_t> not_streamed_{0};

  std::mutex observers_mu_;
  std::unordered_map<std::thread::id, std::unique_ptr<StreamObserver>> observers_;

  std::mutex tally_mu_;  // guards the tallies below
  std::int64_t done_ = 0;
  Counts outcome_counts_{};
  std::vector<std::pair<std::string, Counts>> controllers_;

  std::mutex mu_;  // guards the sweep info, the start/end flags and start_
  std::condition_variable cv_;
  SweepInfo info_;
  Clock::time_point start_;
  bool start_pending_ = false, end_pending_ = false, stopping_ = false;
  std::int64_t end_done_ = 0;
  double end_wall_s_ = 0;
  bool end_interrupted_ = false;

  // Publisher thread only.
  std::thread thread_;
  StateRecord st_rec_;
  EpisodeRecord ep_rec_;
  vsbench::state_t state_msg_;
  vsbench::episodes_t batch_msg_;
  std::int64_t states_sent_ = 0, batches_sent_ = 0, episodes_sent_ = 0;
  const bool paced_ = config_.url.rfind("udpm://", 0) == 0 || config_.url.empty();
  Clock::time_point next_send_{};
};

const std::string kUdpmScheme = "udpm://";

// The group and port a udpm:// URL names ("udpm://GROUP:PORT?..."); each one the URL leaves out
// keeps the value *host or *port has.
void read_udpm_address(const std::string& url, std::string* host, int* port) {
  std::string addr = url.substr(kUdpmScheme.size());
  addr = addr.substr(0, addr.find_first_of("?/"));
  const std::size_t colon = addr.find(':');
  if (colon != 0 && !addr.empty()) *host = addr.substr(0, colon);
  if (colon != std::string::npos) *port = std::atoi(addr.substr(colon + 1).c_str());
}

// udpm:// needs a multicast route; LCM's own check prints a page to stderr. Ask the kernel
// first (connect() on a UDP socket sends nothing) so the warning is ours and says how to fix it.
bool multicast_route_ok(const std::string& url, std::string* why) {
  if (url.compare(0, kUdpmScheme.size(), kUdpmScheme) != 0) return true;
  // What the URL leaves out is LCM's own group and port, the ones the default URL names.
  std::string host;
  int port = 0;
  read_udpm_address(spec::kDefaultTelemetryUrl, &host, &port);
  read_udpm_address(url, &host, &port);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &sa.sin_addr) != 1) return true;  // LCM will say why
  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return true;
  const int rc = connect(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa);
  const int err = errno;
  close(fd);
  if (rc == 0) return true;
  *why = "no route to the multicast group " + host + " (" + std::strerror(err) +
         "); as root, `ip route replace 224.0.0.0/4 dev lo` fixes it (or log to a file: "
         "vsrun --lcm-log /tmp/sweep.lcmlog)";
  return false;
}

// Creates the LCM instance with stderr captured, so that its messages become part of our one
// warning instead of extra lines. Called before the sweep's threads start.
std::unique_ptr<lcm::LCM> create_lcm(const std::string& url, std::string* captured) {
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = tmp ? dup(STDERR_FILENO) : -1;
  if (saved >= 0) dup2(fileno(tmp), STDERR_FILENO);
  auto lcm = std::make_unique<lcm::LCM>(url);
  std::fflush(stderr);
  if (saved >= 0) {
    dup2(saved, STDERR_FILENO);
    close(saved);
    std::rewind(tmp);
    char line[512];
    while (std::fgets(line, sizeof line, tmp)) {
      std::string s(line);
      while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
      if (s.empty()) continue;
      if (!captured->empty()) captured->append("; ");
      captured->append(s);
    }
  }
  if (tmp) std::fclose(tmp);
  return lcm;
}

}  // namespace

std::unique_ptr<SweepObserver> make_lcm_telemetry(const TelemetryConfig& config,
                                                  std::string* warning) {
  std::string dummy;
  std::string& w = warning ? *warning : dummy;
  w.clear();
  if (!config.enabled) return std::make_unique<NoTelemetry>();
  std::string why;
  if (!multicast_route_ok(config.url, &why)) {
    w = "telemetry off: " + why + "; the sweep continues without it";
    return std::make_unique<NoTelemetry>();
  }
  std::string lcm_said;
  auto lcm = create_lcm(config.url, &lcm_said);
  if (!lcm->good()) {
    w = "telemetry off: LCM cannot start on '" + config.url + "'" +
        (lcm_said.empty() ? std::string() : " (" + lcm_said + ")") +
        "; the sweep continues without it";
    return std::make_unique<NoTelemetry>();
  }
  return std::make_unique<LcmTelemetry>(config, std::move(lcm));
}

}  // namespace vs::telemetry
