// A sweep: the grid of episodes a spec asks for (controllers x magnitudes x depth modes x
// sigma x trials), run on a pool of threads. Results come back in grid order whatever the
// thread count, so the same spec gives the same numbers on 1 or N threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "camera/sensor.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "episode/trajectory.h"
#include "plant/plant.h"
#include "spec/spec.h"
#include "sweep/sweep_observer.h"

namespace vs {

// How the sweep builds the controller of one entry of `controllers:`.
struct ControllerBinding {
  std::string law;             // the registered law, or the plugin's path (for messages)
  ControllerOptions options;   // gains: the spec's explicit ones or defaults until tuned
  ControllerMaker make;        // make_plan binds registered laws; plugins are bound by the caller
  // A registered law is a function of its inputs; a plugin may keep state or draw random
  // numbers of its own, so its trials always run.
  bool deterministic = false;
};

// What the sweep needs besides the episodes: how to build the pieces each thread owns.
struct SweepSetup {
  EpisodeSetup episode;
  std::map<std::string, ControllerBinding> controllers;  // per entry name
  std::function<std::unique_ptr<Plant>()> make_plant;
  std::function<std::unique_ptr<FeatureSensor>(double sigma_px)> make_sensor;
  // Whether the trials of a noise-free cell (sigma_px = 0) are the same episode: true for the
  // ideal camera on the kinematic plant, where the seed only drives the pixel noise. run_sweep
  // then runs trial 0 of such a cell and writes its result for every trial (wall_us 0 for the
  // copies, which took no time). The arm's rendered image has noise of its own, and outliers
  // (noise.kind gaussian_with_outliers) are drawn at sigma_px 0 too: false.
  bool noise_free_trials_identical = false;
};

// The runtime view of a spec: episodes in grid order plus the setup.
struct SweepPlan {
  std::vector<Episode> episodes;
  SweepSetup setup;
};

// Expands the spec's grid. Gains in setup.controllers are the spec's explicit gains or the
// defaults; tune_gains() fills in `gains: auto`. Entries of kind plugin get no `make`: the
// caller binds them (vsrun loads the library) before running.
SweepPlan make_plan(const spec::Spec& s);

// make_plan(s).setup alone, and the size of make_plan(s).episodes, without expanding the grid
// (a grid may hold 10^7 episodes: validating one takes neither the time nor the memory).
SweepSetup make_setup(const spec::Spec& s);
std::int64_t episode_count(const spec::Spec& s);

// The target of a spec (its camera: spec_yaml.h intrinsics_of and lens_of).
Target target_of(const spec::Spec& s);
Task task_of(const spec::Spec& s);  // the task of a spec (feature axis, explicit pose(s))
// poses.csv of the results folder for task kinds poses and random_pose ("" for the others):
// one row per pose index (the episodes' magnitude), the initial camera pose T_goal_cam as
// translation (m) and theta*u (deg) to 17 significant digits, and how many draws were refused
// before it (0 for explicit poses).
std::string initial_poses_csv(const spec::Spec& s);

struct SweepOutput {
  std::vector<EpisodeResult> results;        // indexed like plan.episodes
  // Recorded episodes, by episode id; empty when they were streamed to their files
  // (SweepRunOptions::trajectory_folder), which are in trajectory_files by file name, with
  // their sha256. A file that could not be written stops the sweep: trajectory_error says why.
  std::map<std::int64_t, Trajectory> trajectories;
  std::map<std::string, std::string> trajectory_files;
  std::string trajectory_error;
  std::int64_t done = 0;
  bool interrupted = false;
  double wall_s = 0;
  std::int64_t iterations = 0;               // servo iterations over all episodes
};

struct SweepRunOptions {
  int threads = 1;
  // Set (e.g. on SIGINT) to stop: no episode is started, and the running ones stop within an
  // iteration and are discarded (out.interrupted).
  const std::atomic<bool>* stop = nullptr;
  SweepObserver* observer = nullptr;
  std::string name;
  std::string sha256;
  // Only run the episodes for which this returns true (shards, resume); null = all.
  std::function<bool(std::int64_t index)> select;
  // Empty: recorded episodes' trajectories are kept in SweepOutput::trajectories. A folder
  // (created if missing): each is streamed to <folder>/<trajectory_filename> as its rows come,
  // no row kept in memory (sweep/trajectory_stream.h).
  std::string trajectory_folder;
};

// Throws the first exception a worker threw (a controller's, std::bad_alloc) after every thread
// has stopped.
SweepOutput run_sweep(const SweepPlan& plan, const SweepRunOptions& opts);

// The controller of entry `name`, built by its binding. Throws when the entry is missing or
// unbound, or the law builds nothing (a validated, bound spec never does).
std::unique_ptr<Controller> make_bound_controller(const SweepSetup& setup, const std::string& name);

}  // namespace vs
