#include "sweep/sweep.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "geometry/angles.h"
#include "plant/kinematic_plant.h"
#include "sweep/plant_factory.h"
#include "geometry/grid_value.h"
#include "spec/spec_yaml.h"
#include "results/tables.h"
#include "sweep/seeding.h"
#include "sweep/trajectory_stream.h"

namespace vs {

Target target_of(const spec::Spec& s) { return spec::target_of(s.target); }

namespace {

bool near_any(const std::vector<double>& vals, double x) {
  return std::any_of(vals.begin(), vals.end(),
                     [&](double v) { return same_grid_value(v, x); });
}

bool selected(const spec::EpisodeSelector& sel, const Episode& ep) {
  if (!sel.controller.empty() &&
      std::find(sel.controller.begin(), sel.controller.end(), ep.controller) == sel.controller.end())
    return false;
  if (!sel.magnitude.empty() && !near_any(sel.magnitude, ep.magnitude)) return false;
  if (!sel.depth.empty() &&
      std::find(sel.depth.begin(), sel.depth.end(), ep.depth) == sel.depth.end())
    return false;
  if (!sel.sigma_px.empty() && !near_any(sel.sigma_px, ep.sigma_px)) return false;
  if (!sel.trial.empty() &&
      std::find(sel.trial.begin(), sel.trial.end(), ep.trial) == sel.trial.end())
    return false;
  return true;
}

}  // namespace

Task task_of(const spec::Spec& s) {
  Task t;
  t.kind = s.task.kind;
  t.feature_axis = s.task.feature_axis;
  for (int i = 0; i < 3; ++i) {
    t.pose_translation_m(i) = s.task.pose_translation_m[i];
    t.pose_theta_u_rad(i) = rad_from_deg(s.task.pose_theta_u_deg[i]);
  }
  if (s.task.kind == TaskKind::kPoses)
    for (const spec::RigidSpec& r : s.task.poses) t.poses.push_back(pose_of(r));
  if (s.task.kind == TaskKind::kRandomPose) t.poses = spec::random_poses_of(s).poses;
  return t;
}

std::string initial_poses_csv(const spec::Spec& s) {
  std::vector<Pose> poses;
  std::vector<int> redraws;
  if (s.task.kind == TaskKind::kRandomPose) {
    const RandomPoses drawn = spec::random_poses_of(s);
    poses = drawn.poses;
    redraws = drawn.redraws;
  } else if (s.task.kind == TaskKind::kPoses) {
    poses = task_of(s).poses;
    redraws.assign(poses.size(), 0);
  } else {
    return "";
  }
  std::string out = "magnitude,tx_m,ty_m,tz_m,theta_ux_deg,theta_uy_deg,theta_uz_deg,redraws\n";
  char buf[400];
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d& t = poses[i].t;
    const Eigen::Vector3d w = theta_u(poses[i].R).unaryExpr(&deg_from_rad);
    std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", i, t.x(), t.y(),
                  t.z(), w.x(), w.y(), w.z(), redraws[i]);
    out += buf;
  }
  return out;
}

SweepSetup make_setup(const spec::Spec& s) {
  SweepSetup setup;
  const Intrinsics K = spec::intrinsics_of(s.camera);
  setup.episode.target = target_of(s);
  setup.episode.halt = s.servo().halt;
  for (const spec::ControllerEntry& c : s.servo().controllers) {
    ControllerBinding b;
    b.options.intrinsics = K;
    auto it = s.servo().gains.explicit_gains.find(c.name);
    if (it != s.servo().gains.explicit_gains.end())
      for (int i = 0; i < 6; ++i) b.options.gains(i) = it->second[i];
    switch (c.kind) {
      case spec::ControllerEntry::Kind::kLaw:
        b.law = c.law;
        static_cast<LawOptions&>(b.options) = c.options;
        b.make = [law = c.law](const ControllerOptions& o, std::string* why) {
          return make_controller(law, o, why);
        };
        b.deterministic = true;
        break;
      case spec::ControllerEntry::Kind::kPython:  // vsrun binds it (cli/vsrun/python_laws.h)
        b.law = c.python;
        break;
      case spec::ControllerEntry::Kind::kPlugin:
        b.law = c.plugin;
        b.options.params = c.params;
        break;
    }
    setup.controllers[c.name] = std::move(b);
  }
  configure_plant(s, &setup);  // plant, sensor, believed intrinsics: sweep/plant_factory.h
  // Outliers are drawn at sigma_px 0 too: only the other noise kinds are noise-free there.
  setup.noise_free_trials_identical =
      !s.servo().plant.is_puma560() && s.noise.kind != "gaussian_with_outliers";
  return setup;
}

std::int64_t episode_count(const spec::Spec& s) {
  return static_cast<std::int64_t>(s.servo().controller_names().size()) *
         static_cast<std::int64_t>(s.task.magnitudes.values.size()) *
         static_cast<std::int64_t>(s.servo().depth.size()) *
         static_cast<std::int64_t>(s.noise.sigma_px.values.size()) * s.noise.trials;
}

SweepPlan make_plan(const spec::Spec& s) {
  SweepPlan plan;
  plan.setup = make_setup(s);
  const Target target = target_of(s);
  const Task task = task_of(s);

  const std::vector<double>& mags = s.task.magnitudes.values;
  const std::vector<double>& sigmas = s.noise.sigma_px.values;
  // The initial pose depends on the magnitude alone: computed once per magnitude, not per
  // episode (a grid has up to 10^7 of them).
  std::vector<Pose> initial;
  initial.reserve(mags.size());
  for (double m : mags) initial.push_back(initial_camera_pose(task, m, target));
  const std::string task_word = task_name(s.task.kind);
  plan.episodes.reserve(static_cast<std::size_t>(episode_count(s)));
  std::int64_t id = 0;
  for (const std::string& c : s.servo().controller_names())
    for (std::size_t mi = 0; mi < mags.size(); ++mi)
      for (DepthMode d : s.servo().depth)
        for (double sigma : sigmas)
          for (int trial = 0; trial < s.noise.trials; ++trial) {
            const double m = mags[mi];
            Episode ep;
            ep.id = id++;
            ep.controller = c;
            ep.task = task_word;
            ep.magnitude = m;
            ep.depth = d;
            ep.sigma_px = sigma;
            ep.trial = trial;
            ep.seed = episode_seed(s.seed, m, d, sigma, trial);
            ep.T_goal_cam_initial = initial[mi];
            ep.record = std::any_of(s.servo().record.begin(), s.servo().record.end(),
                                    [&](const spec::EpisodeSelector& sel) { return selected(sel, ep); });
            plan.episodes.push_back(std::move(ep));
          }
  return plan;
}

namespace {

// Keeps the trajectory of a recorded episode and forwards to a telemetry observer.
class ThreadObserver final : public EpisodeObserver {
 public:
  Trajectory* sink = nullptr;          // kept in memory, or
  TrajectoryStream* stream = nullptr;  // written to its file
  EpisodeObserver* forward = nullptr;
  std::int64_t iterations = 0;

  void on_start(const Episode& ep) override {
    if (forward) forward->on_start(ep);
  }
  void on_iteration(const IterationState& st) override {
    ++iterations;
    if (sink || stream) {
      TrajectoryRow r;
      r.iteration = st.iteration;
      r.mean_error_px = st.mean_error_px;
      r.measured_px = st.measured_px;
      r.goal_px = st.goal_px;
      r.twist = st.twist;
      r.position_m = st.T_goal_cam.t;
      r.theta_u_rad = theta_u(st.T_goal_cam.R);
      r.num_joints = st.num_joints;
      r.joints_rad = st.joints_rad;
      if (stream)
        stream->add(r);
      else
        sink->push_back(std::move(r));
    }
    if (forward) forward->on_iteration(st);
  }
  void on_end(const Episode& ep, const EpisodeResult& r) override {
    if (forward) forward->on_end(ep, r);
  }
};

}  // namespace

std::unique_ptr<Controller> make_bound_controller(const SweepSetup& setup, const std::string& name) {
  const auto it = setup.controllers.find(name);
  if (it == setup.controllers.end())
    throw std::logic_error("controller '" + name + "' is not in the sweep's setup");
  const ControllerBinding& b = it->second;
  if (!b.make) throw std::logic_error("controller '" + name + "' (" + b.law + ") is not bound");
  std::string why;
  std::unique_ptr<Controller> c = b.make(b.options, &why);
  if (!c) throw std::runtime_error("controller '" + name + "': " + why);
  return c;
}

namespace {

// A trial of a noise-free cell whose result is trial 0's (SweepSetup::noise_free_trials_identical).
struct TrialCopy {
  std::int64_t copy, source;  // grid indices
};

// Takes out of `queue` the trials k > 0 of noise-free cells whose trial 0 runs in this run too
// (a shard may hold a later trial without its trial 0: that one runs). A recorded trial runs,
// so that its trajectory and live state are its own.
bool same_cell(const Episode& first, const Episode& ep) {
  return first.trial == 0 && first.controller == ep.controller && first.task == ep.task &&
         first.magnitude == ep.magnitude && first.depth == ep.depth &&
         first.sigma_px == ep.sigma_px;
}

std::vector<TrialCopy> split_identical_trials(const SweepPlan& plan,
                                              std::vector<std::int64_t>* queue) {
  std::vector<TrialCopy> copies;
  if (!plan.setup.noise_free_trials_identical) return copies;
  std::vector<char> queued(plan.episodes.size(), 0);
  for (std::int64_t i : *queue) queued[i] = 1;
  std::vector<std::int64_t> kept;
  kept.reserve(queue->size());
  for (std::int64_t i : *queue) {
    const Episode& ep = plan.episodes[i];
    const auto b = plan.setup.controllers.find(ep.controller);
    // Trials are the innermost loop of the grid (make_plan): trial 0 is `trial` places back.
    const std::int64_t source = i - ep.trial;
    const bool copy = ep.trial > 0 && ep.sigma_px == 0.0 && !ep.record &&
                      b != plan.setup.controllers.end() && b->second.deterministic &&
                      source >= 0 && queued[source] && same_cell(plan.episodes[source], ep);
    if (copy)
      copies.push_back({i, source});
    else
      kept.push_back(i);
  }
  *queue = std::move(kept);
  return copies;
}

// The grid indices this run executes (opts.select: a shard's slice, or what a journal lacks).
std::vector<std::int64_t> selected_episodes(const SweepPlan& plan, const SweepRunOptions& opts) {
  const std::int64_t n = static_cast<std::int64_t>(plan.episodes.size());
  std::vector<std::int64_t> queue;
  queue.reserve(n);
  for (std::int64_t i = 0; i < n; ++i)
    if (!opts.select || opts.select(i)) queue.push_back(i);
  return queue;
}

// The pieces one worker thread owns, so that no mutable state is shared in the loop: the plant,
// and a controller per entry and a sensor per sigma_px, each built at its first episode.
class ThreadPieces {
 public:
  // `cancel`: the run's interrupt flag, which the plant checks between physics steps and the
  // sensor while it renders (an episode checks it once an iteration, and an iteration of the arm
  // may take seconds).
  ThreadPieces(const SweepSetup& setup, const std::atomic<bool>* cancel)
      : setup_(setup), plant_(setup.make_plant()), cancel_(cancel) {
    plant_->set_cancel(cancel);
  }

  Controller& controller(const std::string& entry) {
    std::unique_ptr<Controller>& c = controllers_[entry];
    if (!c) c = make_bound_controller(setup_, entry);
    return *c;
  }
  FeatureSensor& sensor(double sigma_px) {
    std::unique_ptr<FeatureSensor>& s = sensors_[sigma_px];
    if (!s) {
      s = setup_.make_sensor(sigma_px);
      s->set_cancel(cancel_);
    }
    return *s;
  }
  Plant& plant() { return *plant_; }

 private:
  const SweepSetup& setup_;
  std::unique_ptr<Plant> plant_;
  const std::atomic<bool>* cancel_;
  std::map<std::string, std::unique_ptr<Controller>> controllers_;
  std::map<double, std::unique_ptr<FeatureSensor>> sensors_;
};

// The episodes of one run on a pool of threads, and what the threads share: the queue they take
// episodes from, the counters, and per grid index the result, whether the episode ran and the
// iterations it simulated (each written by one thread, read after the join).
class EpisodePool {
 public:
  EpisodePool(const SweepPlan& plan, const SweepRunOptions& opts,
              const std::vector<std::int64_t>& queue, SweepOutput* out)
      : plan_(plan), opts_(opts), queue_(queue), out_(out), setup_(plan.setup.episode),
        ran_(plan.episodes.size(), 0), simulated_(plan.episodes.size(), 0) {
    // An episode stops within an iteration of opts.stop; one that was stopped is discarded.
    setup_.cancel = opts.stop;
  }

  // Runs the queue on `threads` threads (on this one when 1). The first exception a worker
  // throws (std::bad_alloc) stops the others, and is rethrown once every thread has stopped.
  void run(int threads) {
    if (threads == 1) {
      work_or_fail();
    } else {
      std::vector<std::thread> pool;
      try {
        for (int t = 0; t < threads; ++t) pool.emplace_back([this] { work_or_fail(); });
      } catch (const std::system_error&) {
        // The system starts fewer threads than asked: those started share the queue (the
        // results do not depend on how many), or this one runs it.
        if (pool.empty()) work_or_fail();
      }
      for (std::thread& th : pool) th.join();
    }
    if (failure_) std::rethrow_exception(failure_);
  }

  // The copies of noise-free trials, in grid order, once their trial 0 has run. A copy counts
  // the iterations its trial 0 simulated, as if it had run, and took no time (wall_us 0).
  void copy_trials(const std::vector<TrialCopy>& copies) {
    for (const TrialCopy& c : copies) {
      if (!ran_[c.source]) continue;
      EpisodeResult r = out_->results[c.source];
      r.wall_us = 0;
      ran_[c.copy] = 1;
      iterations_.fetch_add(simulated_[c.source], std::memory_order_relaxed);
      report(plan_.episodes[c.copy], r);
    }
  }

  std::int64_t done() const { return done_.load(); }
  std::int64_t iterations() const { return iterations_.load(); }

 private:
  bool stopped() const { return opts_.stop && opts_.stop->load(std::memory_order_relaxed); }

  void work_or_fail() {
    try {
      work();
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex_);
      if (!failure_) failure_ = std::current_exception();
      failed_.store(true);
    }
  }

  // One thread: episodes from the queue until it is empty, the run is stopped or a thread failed.
  void work() {
    ThreadPieces pieces(plan_.setup, opts_.stop);
    ThreadObserver tobs;
    for (;;) {
      if (stopped() || failed_.load()) return;
      const std::int64_t k = next_.fetch_add(1);
      if (k >= static_cast<std::int64_t>(queue_.size())) return;
      const Episode& ep = plan_.episodes[queue_[k]];
      Trajectory traj;
      TrajectoryStream stream;
      const bool streamed = ep.record && !opts_.trajectory_folder.empty();
      if (streamed && !open_stream(ep, &stream)) return;
      tobs.sink = ep.record && !streamed ? &traj : nullptr;
      tobs.stream = streamed ? &stream : nullptr;
      tobs.forward = opts_.observer ? opts_.observer->episode_observer(ep) : nullptr;
      tobs.iterations = 0;
      const EpisodeResult r = run_episode(ep, setup_, pieces.controller(ep.controller),
                                          pieces.plant(), pieces.sensor(ep.sigma_px), &tobs);
      if (stopped()) return;
      if (streamed && !close_stream(ep, &stream)) return;
      ran_[ep.id] = 1;
      simulated_[ep.id] = tobs.iterations;
      iterations_.fetch_add(tobs.iterations, std::memory_order_relaxed);
      if (ep.record && !streamed) {
        std::lock_guard<std::mutex> lock(trajectory_mutex_);
        out_->trajectories[ep.id] = std::move(traj);
      }
      report(ep, r);
    }
  }

  // A recorded episode's trajectory file: opened before it runs, its sha256 kept once it has
  // run. A file that cannot be written stops the sweep (as a failed worker does, without an
  // exception: the run reports SweepOutput::trajectory_error).
  bool open_stream(const Episode& ep, TrajectoryStream* stream) {
    std::string error;
    if (::mkdir(opts_.trajectory_folder.c_str(), 0755) != 0 && errno != EEXIST)
      error = "cannot create " + opts_.trajectory_folder + ": " + std::strerror(errno);
    if (error.empty() &&
        stream->open(opts_.trajectory_folder + "/" + trajectory_filename(ep), &error))
      return true;
    return stream_failed(error);
  }
  bool close_stream(const Episode& ep, TrajectoryStream* stream) {
    std::string sha, error;
    if (!stream->close(&sha, &error)) return stream_failed(error);
    std::lock_guard<std::mutex> lock(trajectory_mutex_);
    out_->trajectory_files[trajectory_filename(ep)] = sha;
    return true;
  }
  bool stream_failed(const std::string& error) {
    std::lock_guard<std::mutex> lock(trajectory_mutex_);
    if (out_->trajectory_error.empty()) out_->trajectory_error = error;
    failed_.store(true);
    return false;
  }

  // Keeps the result of an episode that ran (or was copied) and tells the observer.
  void report(const Episode& ep, const EpisodeResult& r) {
    out_->results[ep.id] = r;
    const std::int64_t d = done_.fetch_add(1) + 1;
    if (opts_.observer) opts_.observer->on_episode_done(ep, r, d);
  }

  const SweepPlan& plan_;
  const SweepRunOptions& opts_;
  const std::vector<std::int64_t>& queue_;
  SweepOutput* out_;
  EpisodeSetup setup_;
  std::vector<char> ran_;
  std::vector<std::int64_t> simulated_;
  std::atomic<std::int64_t> next_{0}, done_{0}, iterations_{0};
  std::mutex trajectory_mutex_;
  std::atomic<bool> failed_{false};
  std::exception_ptr failure_;
  std::mutex failure_mutex_;
};

}  // namespace

SweepOutput run_sweep(const SweepPlan& plan, const SweepRunOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  // Every entry builds a controller before any episode runs (a worker thread cannot report).
  for (const auto& entry : plan.setup.controllers) make_bound_controller(plan.setup, entry.first);

  std::vector<std::int64_t> queue = selected_episodes(plan, opts);
  const std::vector<TrialCopy> copies = split_identical_trials(plan, &queue);
  const std::int64_t total = static_cast<std::int64_t>(queue.size() + copies.size());
  const int threads = std::max(1, std::min<int>(opts.threads, std::max<std::int64_t>(1, queue.size())));
  if (opts.observer) opts.observer->on_sweep_start(SweepInfo{opts.name, opts.sha256, total, threads});

  SweepOutput out;
  out.results.resize(plan.episodes.size());
  EpisodePool pool(plan, opts, queue, &out);
  pool.run(threads);
  pool.copy_trials(copies);
  out.done = pool.done();
  out.iterations = pool.iterations();
  out.interrupted = out.done < total;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (opts.observer) opts.observer->on_sweep_end(out.done, out.wall_s, out.interrupted);
  return out;
}

}  // namespace vs
