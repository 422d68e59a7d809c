// The LCM publisher end to end: a fake sweep (the observer calls of core/sweep, from two worker
// threads, with known values) publishes; what arrives -- in an LCM log written by the file://
// provider, or across processes over UDP multicast to the stock lcm-logger and to vsspy -- is
// decoded and compared field by field with what was sent.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "telemetry/lcm_telemetry.h"
#include "vsbench/episode_t.hpp"
#include "vsbench/episodes_t.hpp"
#include "vsbench/progress_t.hpp"
#include "vsbench/state_t.hpp"
#include "vsbench/sweep_t.hpp"

namespace vs::telemetry {
namespace {

const char* kControllers[] = {"ibvs", "pcsh"};

// --- The fake sweep: every value is a function of the episode id (and iteration). ---

Episode make_episode(std::int64_t id, std::int64_t recorded_id) {
  Episode ep;
  ep.id = id;
  ep.controller = kControllers[id % 2];
  ep.task = "optical_axis_rotation";
  ep.magnitude = 30.0 + 10.0 * static_cast<double>(id / 2);
  ep.depth = id % 3 == 0 ? DepthMode::kGoal : DepthMode::kTrue;
  ep.sigma_px = 0.5 * static_cast<double>(id % 4);
  ep.trial = static_cast<int>(id % 5);
  ep.seed = 0x9e3779b97f4a7c15ull * static_cast<std::uint64_t>(id + 1);  // > INT64_MAX often
  ep.record = id == recorded_id;
  return ep;
}

int iterations_of(std::int64_t id) { return 5 + static_cast<int>(id % 7); }

EpisodeResult make_result(std::int64_t id) {
  EpisodeResult r;
  r.outcome = static_cast<Outcome>(id % 3 == 2 ? 2 : id % 2);  // converged, steady, timeout
  r.iterations = iterations_of(id);
  r.final_error_px = 0.01 * static_cast<double>(id);
  r.final_true_error_px = 0.02 * static_cast<double>(id);
  r.max_feature_radius_px = 100.0 + static_cast<double>(id);
  r.max_camera_distance_m = 0.001 * static_cast<double>(id);
  r.max_camera_rotation_deg = 1.5 * static_cast<double>(id);
  r.wall_us = 1000 + id;
  return r;
}

IterationState make_state(const Episode& ep, int k) {
  IterationState st;
  st.episode = &ep;
  st.iteration = k;
  const double a = static_cast<double>(ep.id) + 0.001 * k;
  // The paper's four points (IterationState's features have the target's N columns).
  st.measured_px.resize(2, kNumPoints);
  st.true_px.resize(2, kNumPoints);
  st.goal_px.resize(2, kNumPoints);
  for (int i = 0; i < kNumPoints; ++i) {
    st.measured_px.col(i) << a + i, -a - i;
    st.true_px.col(i) << a + i + 0.5, -a - i - 0.5;
    st.goal_px.col(i) << 79.0 * (i % 2 ? 1 : -1), 79.0 * (i / 2 ? 1 : -1);
  }
  st.mean_error_px = 100.0 / (1 + k);
  st.twist.v << 0.1 * a, 0.2, -0.3;
  st.twist.w << 0.01, -0.02 * a, 0.03;
  st.T_goal_cam.R = rotation(Eigen::Vector3d(1, 2, 3), 0.1 * k);
  st.T_goal_cam.t << a, 2 * a, -a;
  st.num_joints = ep.id % 2 ? 6 : 0;
  for (int j = 0; j < kMaxJoints; ++j) st.joints_rad[j] = 0.1 * j + a;
  return st;
}

SweepInfo make_info(std::int64_t n) {
  SweepInfo info;
  info.name = "fake_sweep";
  info.sha256 = std::string(64, 'a');
  info.total = n;
  info.threads = 2;
  return info;
}

// Runs n episodes on two threads through `obs`, as core/sweep does.
void run_fake_sweep(SweepObserver& obs, std::int64_t n, std::int64_t recorded_id,
                    int extra_iterations = 0) {
  obs.on_sweep_start(make_info(n));
  std::atomic<std::int64_t> next{0}, done{0};
  auto worker = [&] {
    for (std::int64_t id; (id = next.fetch_add(1)) < n;) {
      const Episode ep = make_episode(id, recorded_id);
      if (EpisodeObserver* eo = obs.episode_observer(ep)) {
        eo->on_start(ep);
        const int iters = iterations_of(id) + (ep.record ? extra_iterations : 0);
        for (int k = 0; k <= iters; ++k) eo->on_iteration(make_state(ep, k));
        eo->on_end(ep, make_result(id));
      }
      obs.on_episode_done(ep, make_result(id), done.fetch_add(1) + 1);
    }
  };
  std::thread a(worker), b(worker);
  a.join();
  b.join();
  obs.on_sweep_end(done.load(), 0.25, false);
}

// --- Reading what arrived. ---

struct Received {
  std::vector<std::string> channel_order;
  std::vector<vsbench::sweep_t> sweeps;
  std::vector<vsbench::episode_t> episodes;  // the rows of every batch, in the order received
  std::vector<vsbench::episodes_t> batches;
  std::vector<vsbench::progress_t> progress;
  std::vector<vsbench::state_t> states;
  int other = 0;
};

Received read_log(const std::string& path, const std::string& prefix) {
  Received r;
  lcm::LogFile log(path, "r");
  EXPECT_TRUE(log.good()) << path;
  if (!log.good()) return r;
  const TelemetryChannels ch(prefix);
  while (const lcm::LogEvent* ev = log.readNextEvent()) {
    r.channel_order.push_back(ev->channel);
    auto dec = [&](auto& vec) {
      typename std::decay_t<decltype(vec)>::value_type m;
      EXPECT_GE(m.decode(ev->data, 0, ev->datalen), 0) << ev->channel;
      vec.push_back(m);
    };
    if (ev->channel == ch.sweep) dec(r.sweeps);
    else if (ev->channel == ch.episode) {
      dec(r.batches);
      for (const auto& e : r.batches.back().episodes) r.episodes.push_back(e);
    }
    else if (ev->channel == ch.progress) dec(r.progress);
    else if (ev->channel == ch.state) dec(r.states);
    else ++r.other;
  }
  return r;
}

void expect_features(const std::vector<std::vector<double>>& got, const Features& want) {
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kNumPoints));
  for (int i = 0; i < kNumPoints; ++i) {
    ASSERT_EQ(got[i].size(), 2u);
    EXPECT_EQ(got[i][0], want(0, i));
    EXPECT_EQ(got[i][1], want(1, i));
  }
}

// The sweep's START and END on VS_SWEEP, the first and the last message; *sid is their
// sweep id, which every other message carries.
void expect_sweep_start_and_end(const Received& r, std::int64_t n, const TelemetryChannels& ch,
                                std::int64_t* sid) {
  ASSERT_EQ(r.sweeps.size(), 2u);
  EXPECT_EQ(r.other, 0);
  ASSERT_FALSE(r.channel_order.empty());
  EXPECT_EQ(r.channel_order.front(), ch.sweep);
  EXPECT_EQ(r.channel_order.back(), ch.sweep);
  const vsbench::sweep_t& start = r.sweeps[0];
  const vsbench::sweep_t& end = r.sweeps[1];
  EXPECT_EQ(start.event, +vsbench::sweep_t::START);
  EXPECT_EQ(end.event, +vsbench::sweep_t::END);
  EXPECT_EQ(start.name, "fake_sweep");
  EXPECT_EQ(start.sha256, std::string(64, 'a'));
  EXPECT_EQ(start.total, n);
  EXPECT_EQ(start.threads, 2);
  EXPECT_EQ(end.done, n);
  EXPECT_EQ(end.wall_s, 0.25);
  EXPECT_FALSE(end.interrupted);
  *sid = start.sweep_id;
  EXPECT_GT(*sid, 0);
  EXPECT_EQ(end.sweep_id, *sid);
}

// Batches numbered 0, 1, ... in order, each with the running count of rows and at most 128 rows.
void expect_episode_batches(const Received& r, std::int64_t sid) {
  std::int64_t rows = 0;
  for (std::size_t b = 0; b < r.batches.size(); ++b) {
    const vsbench::episodes_t& m = r.batches[b];
    EXPECT_EQ(m.sweep_id, sid);
    EXPECT_EQ(m.batch, static_cast<std::int64_t>(b));
    EXPECT_GE(m.num_episodes, 1);
    EXPECT_LE(m.num_episodes, 128);
    EXPECT_EQ(m.num_episodes, static_cast<std::int32_t>(m.episodes.size()));
    rows += m.num_episodes;
    EXPECT_EQ(m.episodes_sent, rows);
  }
}

// Every episode in exactly one batch, its row equal to the fake sweep's episode and result.
void expect_episode_rows(const Received& r, std::int64_t n, std::int64_t recorded_id,
                         std::int64_t sid) {
  ASSERT_EQ(r.episodes.size(), static_cast<std::size_t>(n));
  std::map<std::int64_t, const vsbench::episode_t*> by_id;
  std::vector<bool> done_seen(n + 1, false);
  for (const auto& m : r.episodes) {
    EXPECT_EQ(m.sweep_id, sid);
    by_id[m.episode_id] = &m;
    ASSERT_GE(m.done, 1);
    ASSERT_LE(m.done, n);
    EXPECT_FALSE(done_seen[m.done]) << "done " << m.done << " twice";
    done_seen[m.done] = true;
  }
  ASSERT_EQ(by_id.size(), static_cast<std::size_t>(n));
  for (std::int64_t id = 0; id < n; ++id) {
    SCOPED_TRACE("episode " + std::to_string(id));
    const Episode ep = make_episode(id, recorded_id);
    const EpisodeResult res = make_result(id);
    const vsbench::episode_t& m = *by_id.at(id);
    EXPECT_EQ(m.controller, ep.controller);
    EXPECT_EQ(m.task, ep.task);
    EXPECT_EQ(m.magnitude, ep.magnitude);
    EXPECT_EQ(m.depth, depth_name(ep.depth));
    EXPECT_EQ(m.sigma_px, ep.sigma_px);
    EXPECT_EQ(m.trial, ep.trial);
    EXPECT_EQ(static_cast<std::uint64_t>(m.seed), ep.seed);
    EXPECT_EQ(m.recorded, ep.record);
    EXPECT_EQ(m.outcome, outcome_name(res.outcome));
    EXPECT_EQ(m.iterations, res.iterations);
    EXPECT_EQ(m.final_error_px, res.final_error_px);
    EXPECT_EQ(m.final_true_error_px, res.final_true_error_px);
    EXPECT_EQ(m.max_feature_radius_px, res.max_feature_radius_px);
    EXPECT_EQ(m.max_camera_distance_m, res.max_camera_distance_m);
    EXPECT_EQ(m.max_camera_rotation_deg, res.max_camera_rotation_deg);
    EXPECT_EQ(m.wall_us, res.wall_us);
  }
}

// Progress: done never decreases; the last one has the final tallies.
void expect_progress(const Received& r, std::int64_t n, std::int64_t sid) {
  ASSERT_GE(r.progress.size(), 1u);
  for (std::size_t i = 1; i < r.progress.size(); ++i)
    EXPECT_GE(r.progress[i].done, r.progress[i - 1].done);
  const vsbench::progress_t& p = r.progress.back();
  EXPECT_EQ(p.sweep_id, sid);
  EXPECT_EQ(p.done, n);
  EXPECT_EQ(p.total, n);
  EXPECT_EQ(p.eta_s, 0.0);
  EXPECT_EQ(p.messages_dropped, 0);
  ASSERT_EQ(p.num_outcomes, kNumOutcomes);
  std::map<std::string, std::vector<std::int64_t>> want;
  std::vector<std::int64_t> want_all(kNumOutcomes, 0);
  for (std::int64_t id = 0; id < n; ++id) {
    auto& w = want[kControllers[id % 2]];
    w.resize(kNumOutcomes, 0);
    ++w[static_cast<int>(make_result(id).outcome)];
    ++want_all[static_cast<int>(make_result(id).outcome)];
  }
  EXPECT_EQ(p.outcome_counts, want_all);
  for (int o = 0; o < kNumOutcomes; ++o) EXPECT_EQ(p.outcomes[o], outcome_name(Outcome(o)));
  ASSERT_EQ(p.num_controllers, 2);
  for (int c = 0; c < 2; ++c) EXPECT_EQ(p.controller_outcome_counts[c], want.at(p.controllers[c]));
}

// VS_STATE: every iteration of the recorded episode, in order, nothing else.
void expect_recorded_states(const Received& r, std::int64_t recorded_id, std::int64_t sid) {
  const Episode rep = make_episode(recorded_id, recorded_id);
  const int iters = iterations_of(recorded_id);
  ASSERT_EQ(r.states.size(), static_cast<std::size_t>(iters + 1));
  ASSERT_FALSE(r.progress.empty());
  EXPECT_EQ(r.progress.back().states_sent, iters + 1);
  for (int k = 0; k <= iters; ++k) {
    SCOPED_TRACE("iteration " + std::to_string(k));
    const vsbench::state_t& m = r.states[k];
    const IterationState st = make_state(rep, k);
    EXPECT_EQ(m.sweep_id, sid);
    EXPECT_EQ(m.episode_id, recorded_id);
    EXPECT_EQ(m.controller, rep.controller);
    EXPECT_EQ(m.task, rep.task);
    EXPECT_EQ(m.magnitude, rep.magnitude);
    EXPECT_EQ(m.depth, depth_name(rep.depth));
    EXPECT_EQ(m.sigma_px, rep.sigma_px);
    EXPECT_EQ(m.trial, rep.trial);
    EXPECT_EQ(m.iteration, k);
    EXPECT_EQ(m.last, k == iters);
    EXPECT_EQ(m.num_points, kNumPoints);
    expect_features(m.measured_px, st.measured_px);
    expect_features(m.true_px, st.true_px);
    expect_features(m.goal_px, st.goal_px);
    EXPECT_EQ(m.mean_error_px, st.mean_error_px);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(m.v_m[i], st.twist.v[i]);
      EXPECT_EQ(m.w_rad[i], st.twist.w[i]);
      EXPECT_EQ(m.camera_t_m[i], st.T_goal_cam.t[i]);
      for (int j = 0; j < 3; ++j) EXPECT_EQ(m.camera_R[i][j], st.T_goal_cam.R(i, j));
    }
    // theta-u is the same rotation: exp of it gives R back (first principles, not the code).
    const Eigen::Vector3d tu(m.camera_theta_u_rad[0], m.camera_theta_u_rad[1],
                             m.camera_theta_u_rad[2]);
    EXPECT_NEAR(tu.norm(), 0.1 * k, 1e-12);
    EXPECT_LT((se3_exp(Eigen::Vector3d::Zero(), tu).R - st.T_goal_cam.R).norm(), 1e-12);
    ASSERT_EQ(m.num_joints, st.num_joints);
    for (int j = 0; j < m.num_joints; ++j) EXPECT_EQ(m.joints_rad[j], st.joints_rad[j]);
  }
}

// Every message of the fake sweep of n episodes arrived, in order, with its exact contents
// (LCM carries doubles bit for bit, so equality is exact). A part's fatal failure ends the
// check, as the later parts read what it asserted.
void expect_complete_sweep(const Received& r, std::int64_t n, std::int64_t recorded_id,
                           const std::string& prefix) {
  std::int64_t sid = 0;
  expect_sweep_start_and_end(r, n, TelemetryChannels(prefix), &sid);
  if (testing::Test::HasFatalFailure()) return;
  expect_episode_batches(r, sid);
  expect_episode_rows(r, n, recorded_id, sid);
  if (testing::Test::HasFatalFailure()) return;
  expect_progress(r, n, sid);
  if (testing::Test::HasFatalFailure()) return;
  expect_recorded_states(r, recorded_id, sid);
}

std::string temp_path(const std::string& name) {
  return (testing::TempDir().empty() ? std::string("/tmp/") : testing::TempDir()) + "vs_tele_" +
         std::to_string(getpid()) + "_" + name;
}

bool file_exists(const std::string& p) { return std::ifstream(p).good(); }

TelemetryConfig file_config(const std::string& path) {
  TelemetryConfig c;
  c.url = "file://" + path + "?mode=w";
  c.channel_prefix = "T_";
  return c;
}

// The publisher's defaults are the spec's: a spec without telemetry: gets what a default
// TelemetryConfig does.
TEST(TelemetryLocal, ConfigDefaultsAreTheSpecs) {
  const TelemetryConfig from_spec = config_from_spec(spec::TelemetrySpec{}), plain;
  EXPECT_EQ(from_spec.enabled, plain.enabled);
  EXPECT_EQ(from_spec.url, plain.url);
  EXPECT_EQ(from_spec.channel_prefix, plain.channel_prefix);
  EXPECT_EQ(from_spec.state, plain.state);
  EXPECT_EQ(from_spec.every_n, plain.every_n);
  EXPECT_EQ(from_spec.max_state_rate_hz, plain.max_state_rate_hz);
}

// --- In-process, through the file:// provider. ---

TEST(TelemetryLocal, EveryMessageArrivesWithItsContents) {
  const std::string path = temp_path("all.lcmlog");
  std::string warning = "not cleared";
  {
    auto obs = make_lcm_telemetry(file_config(path), &warning);
    EXPECT_EQ(warning, "");
    run_fake_sweep(*obs, 40, 3);
  }
  expect_complete_sweep(read_log(path, "T_"), 40, 3, "T_");
  std::remove(path.c_str());
}

TEST(TelemetryLocal, EveryNthEpisodeStreamsWhole) {
  const std::string path = temp_path("every_n.lcmlog");
  TelemetryConfig c = file_config(path);
  c.state = TelemetryConfig::StateMode::every_n;
  c.every_n = 5;
  c.max_state_rate_hz = 0;  // no limit
  {
    auto obs = make_lcm_telemetry(c, nullptr);
    run_fake_sweep(*obs, 40, 3);
  }
  const Received r = read_log(path, "T_");
  std::map<std::int64_t, int> per_episode;
  for (const auto& s : r.states) ++per_episode[s.episode_id];
  std::map<std::int64_t, int> want;
  for (std::int64_t id = 0; id < 40; id += 5) want[id] = iterations_of(id) + 1;
  EXPECT_EQ(per_episode, want);
  EXPECT_EQ(r.progress.back().episodes_not_streamed, 0);
  std::remove(path.c_str());
}

TEST(TelemetryLocal, RateLimitSkipsWholeEpisodesAndCountsThem) {
  const std::string path = temp_path("rate.lcmlog");
  TelemetryConfig c = file_config(path);
  c.state = TelemetryConfig::StateMode::every_n;
  c.every_n = 1;
  c.max_state_rate_hz = 1;  // burst of 2 states: the first episode, then debt for seconds
  {
    auto obs = make_lcm_telemetry(c, nullptr);
    run_fake_sweep(*obs, 40, -1);
  }
  const Received r = read_log(path, "T_");
  std::map<std::int64_t, int> per_episode;
  for (const auto& s : r.states) ++per_episode[s.episode_id];
  // The fake sweep takes milliseconds: at most the two episodes started on the two threads
  // before the first state was paid for stream, each complete.
  EXPECT_GE(per_episode.size(), 1u);
  EXPECT_LE(per_episode.size(), 2u);
  for (const auto& [id, count] : per_episode) EXPECT_EQ(count, iterations_of(id) + 1) << id;
  EXPECT_EQ(r.progress.back().episodes_not_streamed,
            40 - static_cast<std::int64_t>(per_episode.size()));
  EXPECT_EQ(r.episodes.size(), 40u);  // VS_EPISODES is never rate-limited
  std::remove(path.c_str());
}

TEST(TelemetryLocal, WorkersNeverWaitAFullQueueDrops) {
  // One recorded episode of 50,000 iterations pushed as fast as a thread can: the queue
  // (8192) overflows; what is not sent is counted, and on_iteration stays cheap.
  const std::string path = temp_path("flood.lcmlog");
  TelemetryConfig c = file_config(path);
  c.max_state_rate_hz = 0;
  const int extra = 50000;
  double per_call_us = 0;
  {
    auto obs = make_lcm_telemetry(c, nullptr);
    obs->on_sweep_start(make_info(1));
    const Episode ep = make_episode(0, 0);
    EpisodeObserver* eo = obs->episode_observer(ep);
    ASSERT_NE(eo, nullptr);
    eo->on_start(ep);
    std::vector<IterationState> states;
    for (int k = 0; k < extra; ++k) states.push_back(make_state(ep, k));
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& st : states) eo->on_iteration(st);
    eo->on_end(ep, make_result(0));
    per_call_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / extra;
    obs->on_episode_done(ep, make_result(0), 1);
    obs->on_sweep_end(1, 0.1, false);
  }
  const Received r = read_log(path, "T_");
  const auto& p = r.progress.back();
  EXPECT_EQ(static_cast<std::int64_t>(r.states.size()), p.states_sent);
  EXPECT_EQ(p.states_sent + p.messages_dropped, extra);
  EXPECT_LT(per_call_us, 5.0);  // a copy under a lock, never a send
  std::printf("on_iteration: %.3f us per call, %lld of %d states sent\n", per_call_us,
              (long long)p.states_sent, extra);
  std::remove(path.c_str());
}

TEST(TelemetryLocal, OffSendsNothing) {
  const std::string path = temp_path("off.lcmlog");
  TelemetryConfig c = file_config(path);
  c.enabled = false;
  std::string warning = "x";
  auto obs = make_lcm_telemetry(c, &warning);
  EXPECT_EQ(warning, "");
  run_fake_sweep(*obs, 10, 3);
  EXPECT_EQ(obs->episode_observer(make_episode(3, 3)), nullptr);
  EXPECT_FALSE(file_exists(path));  // the provider was never even opened
}

TEST(TelemetryLocal, UrlThatCannotWorkGivesOneWarningAndANoOp) {
  for (const std::string url : {"bogus://nowhere", "file:///nonexistent_dir_vs/x.lcmlog?mode=w",
                                "udpm://999.1.2.3:7667"}) {
    SCOPED_TRACE(url);
    TelemetryConfig c;
    c.url = url;
    std::string warning;
    testing::internal::CaptureStderr();
    auto obs = make_lcm_telemetry(c, &warning);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << "LCM's own messages must be folded into the one warning";
    EXPECT_NE(warning.find("telemetry off"), std::string::npos) << warning;
    EXPECT_NE(warning.find(url), std::string::npos) << warning;
    EXPECT_NE(warning.find("continues"), std::string::npos) << warning;
    EXPECT_EQ(warning.find('\n'), std::string::npos) << "one line";
    ASSERT_NE(obs, nullptr);
    run_fake_sweep(*obs, 10, 3);  // and the sweep runs
  }
}

// --- Across processes over UDP multicast (run in a network namespace by in_netns.sh). ---

const char* kMulticastUrl = spec::kDefaultTelemetryUrl;

pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!out_path.empty()) {
      FILE* f = std::fopen(out_path.c_str(), "w");
      if (f) dup2(fileno(f), STDOUT_FILENO);
    }
    std::vector<char*> a;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execv(a[0], a.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A child process that is stopped however the test ends (a failed ASSERT returns early).
struct Child {
  pid_t pid = -1;
  int stop() {  // SIGINT: lcm-logger closes its file
    if (pid <= 0) return -1;
    kill(pid, SIGINT);
    return wait();
  }
  int wait() {
    const int rc = wait_exit(pid);
    pid = -1;
    return rc;
  }
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
};

std::string slurp(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string totals_line(const std::string& out) {
  const auto at = out.rfind("totals: ");
  return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
}

// The whitespace-separated words of the last line of `out` that starts with `first`.
std::vector<std::string> table_row(const std::string& out, const std::string& first) {
  std::vector<std::string> row;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (!w.empty() && w[0] == first) row = w;
  }
  return row;
}

// A listener is ready once it receives: publish probes until a probe shows up in its output.
// (A sleep would do on most machines; this cannot be too short.)
void wait_until_listening(lcm::LCM& lcm, const std::string& channel,
                          const std::function<bool()>& heard) {
  for (int i = 0; i < 200 && !heard(); ++i) {
    lcm.publish(channel, "probe", 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
}

TEST(TelemetryMulticast, LoggerAndVsspyInOtherProcessesReceiveEverything) {
  const std::string log = temp_path("mc.lcmlog"), spy_out = temp_path("spy.txt");
  // Record only our prefix: the readiness probes go to another channel.
  Child logger{spawn({VS_LCM_LOGGER, "-q", "-f", "-c", "M_VS_.*|M_PROBE",
                              std::string("--lcm-url=") + kMulticastUrl, "--flush-interval=10", log}, "")};
  Child spy{spawn({VS_VSSPY, "--url", kMulticastUrl, "--prefix", "M_", "--plain",
                           "--timeout", "30"}, spy_out)};
  {
    lcm::LCM probe(kMulticastUrl);
    ASSERT_TRUE(probe.good());
    // lcm-logger has flushed a probe to its file once it listens; vsspy subscribes before it
    // prints its first line (its live view starts with the header).
    wait_until_listening(probe, "M_PROBE", [&] {
      return file_exists(log) && slurp(log).find("probe") != std::string::npos;
    });
    for (int i = 0; i < 200 && slurp(spy_out).empty(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  TelemetryConfig c;
  c.url = kMulticastUrl;
  c.channel_prefix = "M_";
  std::string warning;
  {
    auto obs = make_lcm_telemetry(c, &warning);
    EXPECT_EQ(warning, "");
    run_fake_sweep(*obs, 40, 3);
  }
  EXPECT_EQ(spy.wait(), 0) << slurp(spy_out);  // exits by itself at the sweep's end
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // logger flushes every 10 ms
  logger.stop();

  Received r = read_log(log, "M_");
  // Drop the probes, then everything else is the sweep.
  std::vector<std::string> order;
  for (const auto& ch : r.channel_order)
    if (ch != "M_PROBE") order.push_back(ch);
  r.other = 0;
  r.channel_order = order;
  expect_complete_sweep(r, 40, 3, "M_");

  const std::string live = slurp(spy_out);
  const int states = iterations_of(3) + 1;
  const std::string want = "totals: done=40 total=40 episodes=40 batches=" +
                           std::to_string(r.batches.size()) + " states=" +
                           std::to_string(states) + " progress=" +
                           std::to_string(r.progress.size()) +
                           " sweep_start=1 sweep_end=1 undecodable=0";
  EXPECT_EQ(totals_line(live), want) << live;
  EXPECT_NE(live.find("vsspy: sweep ended"), std::string::npos) << live;
  EXPECT_NE(live.find("dropped: 0 episodes lost on the network, 0 messages dropped by the "
                      "publisher, 0 episodes not streamed"), std::string::npos) << live;
  // The streamed episode's error curve: one bar per iteration (the fake episode's error falls
  // as 100 / (1 + k), so the first bar is the highest and the last the lowest).
  const auto curve_at = live.find("error: \u2588");
  ASSERT_NE(curve_at, std::string::npos) << live;
  const std::string curve = live.substr(curve_at + 7, live.find(' ', curve_at + 7) - curve_at - 7);
  EXPECT_EQ(curve.size(), 3u * static_cast<std::size_t>(states)) << curve;  // 3 UTF-8 bytes each
  EXPECT_EQ(curve.substr(curve.size() - 3), "\u2581") << curve;

  // The same totals from the recording.
  const std::string replay_out = temp_path("replay.txt");
  EXPECT_EQ(wait_exit(spawn({VS_VSSPY, "--log", "file://" + log, "--prefix", "M_", "--plain"},
                            replay_out)), 0);
  const std::string replay = slurp(replay_out);
  EXPECT_EQ(totals_line(replay), want) << replay;
  // The tally table: ibvs has ids 0,2,..,38: outcome timeout for id%3==2 (7 of them), else
  // converged (13); pcsh: ids 1..39: timeout 6, steady 14. Columns: the outcomes that occur.
  EXPECT_EQ(table_row(replay, "controller"),
            (std::vector<std::string>{"controller", "converged", "steady", "timeout", "total",
                                      "success"}));
  EXPECT_EQ(table_row(replay, "ibvs"),
            (std::vector<std::string>{"ibvs", "13", "0", "7", "20", "65.0%"}));
  EXPECT_EQ(table_row(replay, "pcsh"),
            (std::vector<std::string>{"pcsh", "0", "14", "6", "20", "70.0%"}));
  EXPECT_EQ(table_row(replay, "all"),
            (std::vector<std::string>{"all", "13", "14", "13", "40", "67.5%"}));
  for (const auto& p : {log, spy_out, replay_out}) std::remove(p.c_str());
}

TEST(TelemetryMulticast, OffSendsNothingOnTheNetwork) {
  const std::string log = temp_path("off_mc.lcmlog");
  Child logger{spawn({VS_LCM_LOGGER, "-q", "-f", std::string("--lcm-url=") + kMulticastUrl,
                              "--flush-interval=10", log}, "")};
  {
    lcm::LCM probe(kMulticastUrl);
    ASSERT_TRUE(probe.good());
    wait_until_listening(probe, "PROBE", [&] {
      return file_exists(log) && slurp(log).find("probe") != std::string::npos;
    });
  }
  TelemetryConfig c;
  c.url = kMulticastUrl;
  c.enabled = false;
  {
    auto obs = make_lcm_telemetry(c, nullptr);
    run_fake_sweep(*obs, 20, 3);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  logger.stop();
  const Received r = read_log(log, "");
  EXPECT_TRUE(r.sweeps.empty() && r.episodes.empty() && r.progress.empty() && r.states.empty());
  for (const auto& ch : r.channel_order) EXPECT_EQ(ch, "PROBE");
  std::remove(log.c_str());
}

// --- The real vsrun, with lcm-logger in another process. ---

// A small real sweep: 2 controllers x 2 magnitudes x 3 trials, one recorded episode.
std::string write_small_spec(const std::string& name) {
  const std::string path = temp_path(name + ".yaml");
  std::ofstream f(path);
  f << "name: " << name << "\n"
       "task:\n  kind: optical_axis_rotation\n  magnitudes: [60, 90]\n"
       "controllers: [ibvs]\n"
       "depth: [true, goal]\n"
       "noise:\n  sigma_px: [0.5]\n  trials: 3\n"
       "record:\n  - {controller: ibvs, magnitude: 90, depth: true, sigma_px: 0.5, trial: 1}\n";
  return path;
}

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

double num(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

// Runs vsrun on `spec` into `out` while lcm-logger, in another process, writes what it hears
// on the multicast URL to `log`; *r is what the logger received.
void run_vsrun_under_logger(const std::string& spec, const std::string& out,
                            const std::string& log, Received* r) {
  // One worker thread leaves a core to the logger (UDP is lossy when the receiver starves).
  const std::string url = std::string(kMulticastUrl) + "&recv_buf_size=4194304";
  Child logger{spawn({VS_LCM_LOGGER, "-q", "-f", "--lcm-url=" + url,
                              "--flush-interval=10", log}, "")};
  {
    lcm::LCM probe(kMulticastUrl);
    ASSERT_TRUE(probe.good());
    wait_until_listening(probe, "PROBE", [&] {
      return file_exists(log) && slurp(log).find("probe") != std::string::npos;
    });
  }
  const std::string err = temp_path("vsrun.err");
  const pid_t run = fork();
  if (run == 0) {
    FILE* e = std::fopen(err.c_str(), "w");
    if (e) dup2(fileno(e), STDERR_FILENO);
    execl(VS_VSRUN, VS_VSRUN, spec.c_str(), "--out", out.c_str(), "--threads", "1", "--quiet",
          "--no-plots", "--force", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_EQ(wait_exit(run), 0) << slurp(err);
  EXPECT_EQ(slurp(err).find("warning"), std::string::npos) << slurp(err);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  logger.stop();
  *r = read_log(log, "");
}

// Each row of episodes.csv (the spec's 12 episodes) is one VS_EPISODE message, field for field.
void expect_episodes_match_csv(const Received& r,
                               const std::vector<std::vector<std::string>>& rows,
                               const std::string& name) {
  ASSERT_GE(rows.size(), 2u);
  const auto& head = rows[0];
  auto col = [&](const std::string& c) {
    const auto it = std::find(head.begin(), head.end(), c);
    EXPECT_NE(it, head.end()) << c;
    return static_cast<std::size_t>(it - head.begin());
  };
  const std::size_t n = rows.size() - 1;
  EXPECT_EQ(n, 12u);
  ASSERT_EQ(r.sweeps.size(), 2u);
  EXPECT_EQ(r.sweeps[0].name, name);
  EXPECT_EQ(r.sweeps[0].total, static_cast<std::int64_t>(n));
  EXPECT_EQ(r.sweeps[1].done, static_cast<std::int64_t>(n));
  ASSERT_EQ(r.episodes.size(), n);  // every episode result arrived
  ASSERT_FALSE(r.progress.empty());
  EXPECT_EQ(r.progress.back().done, static_cast<std::int64_t>(n));
  std::size_t matched = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& row = rows[i];
    for (const auto& m : r.episodes) {
      if (m.controller != row[col("controller")] || m.magnitude != num(row[col("magnitude")]) ||
          m.depth != row[col("depth")] || m.sigma_px != num(row[col("sigma_px")]) ||
          m.trial != std::stoi(row[col("trial")]))
        continue;
      ++matched;
      EXPECT_EQ(m.task, row[col("task")]);
      EXPECT_EQ(static_cast<std::uint64_t>(m.seed), std::stoull(row[col("seed")]));
      EXPECT_EQ(m.outcome, row[col("outcome")]);
      EXPECT_EQ(m.iterations, std::stoi(row[col("iterations")]));
      EXPECT_EQ(m.final_error_px, num(row[col("final_error_px")]));
      EXPECT_EQ(m.max_feature_radius_px, num(row[col("max_feature_radius_px")]));
      EXPECT_EQ(m.max_camera_distance_m, num(row[col("max_camera_distance_m")]));
      EXPECT_EQ(m.max_camera_rotation_deg, num(row[col("max_camera_rotation_deg")]));
      EXPECT_EQ(m.wall_us, std::stoll(row[col("wall_us")]));
      EXPECT_EQ(m.recorded, m.magnitude == 90 && m.depth == "true_depth" && m.trial == 1);
    }
  }
  EXPECT_EQ(matched, n);
}

// VS_STATE: the recorded episode's trajectory file, row for row.
void expect_states_match_trajectory(const Received& r,
                                    const std::vector<std::vector<std::string>>& traj) {
  ASSERT_GE(traj.size(), 2u);
  ASSERT_EQ(r.states.size(), traj.size() - 1);
  const auto& th = traj[0];
  auto tcol = [&](const std::string& c) {
    return static_cast<std::size_t>(std::find(th.begin(), th.end(), c) - th.begin());
  };
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    SCOPED_TRACE("iteration " + std::to_string(k));
    const auto& m = r.states[k];
    const auto& row = traj[k + 1];
    EXPECT_EQ(m.iteration, std::stoi(row[tcol("iteration")]));
    EXPECT_EQ(m.last, k + 1 == r.states.size());
    EXPECT_EQ(m.mean_error_px, num(row[tcol("mean_error_px")]));
    for (int i = 0; i < kNumPoints; ++i) {
      EXPECT_EQ(m.measured_px[i][0], num(row[tcol("u" + std::to_string(i))]));
      EXPECT_EQ(m.measured_px[i][1], num(row[tcol("v" + std::to_string(i))]));
      EXPECT_EQ(m.goal_px[i][0], num(row[tcol("gu" + std::to_string(i))]));
      EXPECT_EQ(m.goal_px[i][1], num(row[tcol("gv" + std::to_string(i))]));
    }
    const char* v[] = {"vx", "vy", "vz"};
    const char* w[] = {"wx", "wy", "wz"};
    const char* t[] = {"tx", "ty", "tz"};
    const char* ru[] = {"rx", "ry", "rz"};
    for (int j = 0; j < 3; ++j) {
      EXPECT_EQ(m.v_m[j], num(row[tcol(v[j])]));
      EXPECT_EQ(m.w_rad[j], num(row[tcol(w[j])]));
      EXPECT_EQ(m.camera_t_m[j], num(row[tcol(t[j])]));
      EXPECT_NEAR(m.camera_theta_u_rad[j], num(row[tcol(ru[j])]), 1e-12);
    }
  }
}

TEST(TelemetryMulticast, RealVsrunMatchesEpisodesCsvAndTrajectory) {
  ASSERT_TRUE(file_exists(VS_VSRUN)) << VS_VSRUN << " not built (vs_telemetry_tests depends on it)";
  const std::string name = "tele_e2e_" + std::to_string(getpid());
  const std::string spec = write_small_spec(name), out = temp_path("results");
  const std::string log = temp_path("vsrun.lcmlog");
  Received r;
  run_vsrun_under_logger(spec, out, log, &r);
  if (HasFatalFailure()) return;
  expect_episodes_match_csv(r, read_csv(out + "/" + name + "/episodes.csv"), name);
  if (HasFatalFailure()) return;
  expect_states_match_trajectory(
      r, read_csv(out + "/" + name +
                  "/trajectories/ibvs_optical_axis_rotation_90_true_depth_0.5_1.csv"));
  std::remove(log.c_str());
}

// A fast real sweep (10,800 short episodes on two threads: tens of thousands a second on an
// idle machine) loses no episode on the loopback: vsspy in another process counts the rows of
// every VS_EPISODES batch, and they are the rows of episodes.csv.
TEST(TelemetryMulticast, FastSweepLosesNoEpisode) {
  ASSERT_TRUE(file_exists(VS_VSRUN)) << VS_VSRUN << " not built (vs_telemetry_tests depends on it)";
  const std::string name = "tele_fast_" + std::to_string(getpid());
  const std::string spec = temp_path(name + ".yaml"), out = temp_path("results_fast");
  {
    std::ofstream f(spec);
    f << "name: " << name << "\n"
         "task:\n  kind: optical_axis_rotation\n  magnitudes: {from: 10, to: 90, step: 10}\n"
         "controllers: [ibvs, pcsh]\ndepth: [true]\n"
         "noise:\n  sigma_px: [0.2, 0.5]\n  trials: 300\n";
  }
  const std::int64_t n = 2 * 9 * 2 * 300;
  const std::string spy_out = temp_path("spy_fast.txt");
  Child spy{spawn({VS_VSSPY, "--url", kMulticastUrl, "--plain", "--timeout", "60"}, spy_out)};
  for (int i = 0; i < 200 && slurp(spy_out).find("listening") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  const std::string err = temp_path("vsrun_fast.err");
  const pid_t run = fork();
  if (run == 0) {
    FILE* e = std::fopen(err.c_str(), "w");
    if (e) dup2(fileno(e), STDERR_FILENO);
    execl(VS_VSRUN, VS_VSRUN, spec.c_str(), "--out", out.c_str(), "--threads", "2", "--quiet",
          "--no-plots", "--force", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_EQ(wait_exit(run), 0) << slurp(err);
  EXPECT_EQ(spy.wait(), 0) << slurp(spy_out);  // exits by itself at the sweep's end
  EXPECT_EQ(static_cast<std::int64_t>(read_csv(out + "/" + name + "/episodes.csv").size()), n + 1);
  const std::string live = slurp(spy_out);
  const std::string totals = totals_line(live);
  EXPECT_EQ(totals.substr(0, totals.find(" batches=")),
            "totals: done=" + std::to_string(n) + " total=" + std::to_string(n) +
                " episodes=" + std::to_string(n)) << live;
  EXPECT_NE(live.find("dropped: 0 episodes lost on the network, 0 messages dropped by the "
                      "publisher"), std::string::npos) << live;
  std::printf("%s\n", totals.c_str());
  std::remove(spec.c_str());
  std::remove(spy_out.c_str());
}

// --- No multicast route (a namespace with loopback only, as on a fresh machine). ---

TEST(TelemetryNoRoute, OneWarningSaysHowToFixItAndTheSweepRuns) {
  // A URL without a group or port means LCM's own, 239.255.76.67:7667 (LCM's udpm provider).
  for (const std::string url : {std::string(kMulticastUrl), std::string("udpm://?ttl=0"),
                                std::string("udpm://:7667?ttl=0")}) {
    SCOPED_TRACE(url);
    TelemetryConfig c;
    c.url = url;
    std::string warning;
    testing::internal::CaptureStderr();
    auto obs = make_lcm_telemetry(c, &warning);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "");
    EXPECT_NE(warning.find("no route to the multicast group 239.255.76.67 "), std::string::npos)
        << warning;
    EXPECT_NE(warning.find("ip route replace 224.0.0.0/4 dev lo"), std::string::npos) << warning;
    EXPECT_NE(warning.find("continues"), std::string::npos) << warning;
    std::printf("warning: %s\n", warning.c_str());
    run_fake_sweep(*obs, 10, 3);
  }
}

// vsrun with no multicast route, and with a URL that cannot work: one warning line each, exit 0,
// and a complete results folder.
TEST(TelemetryNoRoute, VsrunWarnsOnceAndWritesCompleteResults) {
  ASSERT_TRUE(file_exists(VS_VSRUN)) << VS_VSRUN << " not built (vs_telemetry_tests depends on it)";
  const std::string name = "tele_noroute_" + std::to_string(getpid());
  const std::string spec = write_small_spec(name), out = temp_path("results_noroute");
  for (const std::string set : {"telemetry.enabled=true", "telemetry.url=udpm://not-an-address:1"}) {
    SCOPED_TRACE(set);
    const std::string err = temp_path("noroute.err");
    const pid_t run = fork();
    if (run == 0) {
      FILE* e = std::fopen(err.c_str(), "w");
      if (e) dup2(fileno(e), STDERR_FILENO);
      execl(VS_VSRUN, VS_VSRUN, spec.c_str(), "--out", out.c_str(), "--quiet", "--no-plots",
            "--force", "--set", set.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    ASSERT_EQ(wait_exit(run), 0) << slurp(err);
    const std::string e = slurp(err);
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_NE(e.find("telemetry off"), std::string::npos) << e;
    if (set == "telemetry.enabled=true") {
      EXPECT_NE(e.find("ip route replace 224.0.0.0/4 dev lo"), std::string::npos) << e;
    }
    EXPECT_EQ(read_csv(out + "/" + name + "/episodes.csv").size(), 13u);  // header + 12
    EXPECT_TRUE(file_exists(out + "/" + name +
                            "/trajectories/ibvs_optical_axis_rotation_90_true_depth_0.5_1.csv"));
  }
}

}  // namespace
}  // namespace vs::telemetry
