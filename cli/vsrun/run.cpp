#include "run.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <mutex>
#include <sstream>
#include <thread>

#include "expect_io.h"
#include "external_laws.h"
#include "figures.h"
#include "homography_study.h"
#include "progress.h"
#include "python_laws.h"
#include "results/journal.h"
#include "results/manifest.h"
#include "results/results_dir.h"
#include "results/tables.h"
#include "spec/spec_yaml.h"
#include "sweep/gain_tuning.h"
#include "sweep/shard_lock.h"
#include "sweep/sweep.h"
#ifdef VS_HAVE_TELEMETRY
#include "telemetry/lcm_telemetry.h"
#endif

namespace fs = std::filesystem;

namespace vs::cli {

namespace {

// Journals every finished episode (for --resume).
class JournalObserver final : public SweepObserver {
 public:
  explicit JournalObserver(Journal* j) : j_(j) {}
  void on_episode_done(const Episode& ep, const EpisodeResult& r, std::int64_t) override {
    if (!ep.record) j_->append(ep.id, r);
  }

 private:
  Journal* j_;
};

bool parse_all(const std::vector<std::string>& paths, const RunArgs& args,
               std::vector<spec::Spec>* out) {
  bool ok = true;
  for (const std::string& p : paths) {
    spec::ParseResult r = spec::parse_spec_file(p, args.overrides);
    for (const auto& e : r.errors) std::cerr << e.str() << '\n';
    if (!r.spec || !r.errors.empty()) {
      ok = false;
      continue;
    }
    // A selection that matches no episode of the grid is a spec error, found before running.
    const std::vector<std::string> empty = empty_selections(*r.spec);
    for (const auto& e : empty) std::cerr << e << '\n';
    if (!empty.empty()) {
      ok = false;
      continue;
    }
    // Laws from outside the core are named, then loaded and tried with their options (a
    // plugin, a Python class), before anything runs.
    std::vector<std::string> law_errors;
    if (!check_external_laws(*r.spec, p, args.no_external, &law_errors)) {
      for (const auto& e : law_errors) std::cerr << e << '\n';
      ok = false;
      continue;
    }
    out->push_back(*r.spec);
  }
  return ok;
}

// What determines the gains tune_gains finds for entry `name` of `s`: the resolved spec
// without the parts that only shape the grid of episodes (tuning runs its own noise-free,
// true-depth episodes from its own displacements, so it reads neither the task, the noise, the
// depth estimates nor the seed; if tune_gains ever takes one of them, it must stay in the key),
// with this entry in place of the list of controllers. Everything else stays in the key, so two specs share tuned gains only when
// their work cell, target, camera, halting rules, tuning settings and this law with its
// options are all the same. Plugins are not keyed (their library is the caller's).
std::optional<std::string> tuning_key(const spec::Spec& s, const std::string& name) {
  nlohmann::json j = spec::to_json(s);
  std::size_t index = 0;
  while (index < s.servo().controllers.size() && s.servo().controllers[index].name != name) ++index;
  if (index == s.servo().controllers.size() || s.servo().controllers[index].kind != spec::ControllerEntry::Kind::kLaw)
    return std::nullopt;
  j["tuned_entry"] = j["controllers"].at(index);
  for (const char* grid_only : {"name", "description", "paper", "seed", "task", "depth", "noise",
                                "record", "expect", "controllers", "telemetry"})
    j.erase(grid_only);
  return j.dump();
}

// Gains per controller: explicit ones from the spec, or tuned by simulation (section 3.4).
// The DOFs of all controllers are tuned side by side on the threads (tune_gains), and each
// (law, options, work cell, tuning settings) once per vsrun: the specs of one invocation that
// agree on everything tuning reads (tuning_key) reuse its gains.
// When `stop` is set meanwhile, tuning stops at once and the gains mean nothing (the run
// then ends: nothing tuned is kept).
nlohmann::json resolve_gains(const spec::Spec& s, SweepPlan* plan, int threads,
                             const std::atomic<bool>* stop) {
  static std::map<std::string, std::array<TunedDof, 6>> tuned_before;  // run_one runs one spec at a time
  struct Job {
    std::string name;
    bool tune = false;
    std::array<TunedDof, 6> tuned{};
    std::optional<std::string> key;
    bool cached = false;
  };
  std::vector<Job> jobs;
  for (const std::string& c : s.servo().controller_names()) {
    Job job{c, !(s.servo().gains.explicit_gains.count(c) || !s.servo().gains.automatic), {}, std::nullopt, false};
    if (job.tune) job.key = tuning_key(s, c);
    if (job.key) {
      if (auto it = tuned_before.find(*job.key); it != tuned_before.end()) {
        job.tuned = it->second;
        job.cached = true;
      }
    }
    jobs.push_back(std::move(job));
  }
  GainTuning t(s.servo().gains);
  t.cancel = stop;
  std::vector<GainTuningJob> to_tune;
  for (const Job& job : jobs)
    if (job.tune && !job.cached) {
      const ControllerBinding& b = plan->setup.controllers.at(job.name);
      to_tune.push_back({b.make, b.options});
    }
  const std::vector<std::array<TunedDof, 6>> tuned = tune_gains(to_tune, plan->setup.episode, t, threads);
  std::size_t next = 0;
  for (Job& job : jobs)
    if (job.tune && !job.cached) job.tuned = tuned[next++];
  for (const Job& job : jobs)
    if (job.key && !job.cached) tuned_before[*job.key] = job.tuned;
  // A DOF no gain could tune: an error where the task displaces it, else a warning (gain 0).
  std::string errors;
  for (const Job& job : jobs) {
    if (!job.tune || (stop && stop->load())) continue;
    const TuningCheck c = check_tuned_gains(job.name, job.tuned, spec::dofs_the_task_displaces(s),
                                            t, s.servo().halt.converged_px);
    for (const std::string& w : c.warnings) std::cerr << "vsrun: " << s.name << ": warning: " << w << '\n';
    for (const std::string& e : c.errors) errors += (errors.empty() ? "" : "\n") + s.name + ": " + e;
  }
  if (!errors.empty()) throw GainTuningError(errors);

  nlohmann::json j = nlohmann::json::object();
  for (const Job& job : jobs) {
    ControllerOptions& o = plan->setup.controllers.at(job.name).options;
    nlohmann::json g;
    if (!job.tune) {
      g["source"] = "explicit";
    } else {
      std::vector<int> iters;
      for (int k = 0; k < 6; ++k) {
        o.gains(k) = job.tuned[k].gain;
        iters.push_back(job.tuned[k].iterations);
      }
      std::vector<std::string> found;
      for (int k = 0; k < 6; ++k) found.push_back(gain_found_name(job.tuned[k].found));
      g["source"] = "auto";
      g["tuning_iterations"] = iters;
      g["found"] = found;
    }
    g["gains"] = std::vector<double>(o.gains.data(), o.gains.data() + 6);
    j[job.name] = g;
  }
  return j;
}

bool interrupted(const RunArgs& args) { return args.stop && args.stop->load(); }

// Where a study's files go: results/<name>/ (or, sharded, results/<name>/shards/K-of-N/), and
// beside it in the results root its journal (sweep/shard_lock.h names it and the locks).
struct StudyPaths {
  std::string root;     // the folder the results folder is committed into
  std::string folder;   // the results folder's name in `root`
  std::string study;    // results/<name> (the user-visible study folder)
  std::string journal;  // results/.<name>.journal, a shard's results/.<name>@K-of-N.journal
};

StudyPaths study_paths(const spec::Spec& s, const RunArgs& args) {
  const Shard& shard = args.shard;
  StudyPaths p;
  p.study = (fs::path(args.out_root) / s.name).string();
  p.root = shard.whole() ? args.out_root : (fs::path(p.study) / "shards").string();
  p.folder = shard.whole() ? s.name : shard.folder();
  p.journal = journal_path(args.out_root, s.name, shard);
  return p;
}

// The spec_sha256 of the finished results in `folder`: "" if there are none, nullopt (with
// `why`) if its manifest.json cannot be read.
std::optional<std::string> finished_spec_sha(const std::string& folder, std::string* why) {
  const std::string path = (fs::path(folder) / "manifest.json").string();
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return std::string();
  std::string text;
  Manifest m;
  if (!read_regular_file(path, &text, why, kMaxResultsMetadataBytes) ||
      !read_manifest(text, path, &m, why))
    return std::nullopt;
  return m.spec_sha256;
}

// Whether the journal at `path` has a line after its header (a record of a finished episode).
bool journal_holds_episodes(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return true;  // unreadable: kept, and refused as it is
  char head[4096];
  const ssize_t n = ::pread(fd, head, sizeof head, 0);
  ::close(fd);
  if (n <= 0) return false;
  const void* eol = std::memchr(head, '\n', static_cast<std::size_t>(n));
  return !eol || static_cast<const char*>(eol) + 1 < head + n;
}

// Resume: episodes already in the journal are not run again. Recorded episodes are always
// rerun (their trajectories are not journaled; they are deterministic). Every check is made
// before anything is written; returns 0, or the exit code.
int open_journal(const spec::Spec& s, const RunArgs& args, const StudyPaths& paths,
                 const SweepPlan& plan, const std::string& sha,
                 std::map<std::int64_t, EpisodeResult>* journaled, std::unique_ptr<Journal>* journal) {
  struct stat st {};
  const bool have_journal = ::lstat(paths.journal.c_str(), &st) == 0;
  if (have_journal && !S_ISREG(st.st_mode)) {
    std::cerr << "vsrun: " << paths.journal << " is not a journal file (a link or folder?); "
              << "vsrun does not write through links: remove it\n";
    return 2;
  }
  if (!args.resume) {
    // An interrupted run's episodes are not thrown away unasked (a journal of its header alone,
    // from a run stopped before its first episode, holds nothing to keep).
    if (!have_journal || args.force || !journal_holds_episodes(paths.journal)) return 0;
    std::cerr << "vsrun: " << paths.journal << " is the journal of an interrupted run of "
              << s.name << " (its episodes are kept there): finish it with --resume, or start "
              << "over with --force (which discards it)\n";
    return 2;
  }
  if (!have_journal) {
    if (args.force) return 0;  // --resume --force: start over when there is nothing to resume
    std::cerr << "vsrun: --resume: no journal of " << s.name << " at " << paths.journal
              << " (nothing to resume); run without --resume, with --force to replace "
              << "existing results\n";
    return 2;
  }
  const std::string dest = (fs::path(paths.root) / paths.folder).string();
  std::string why;
  const std::optional<std::string> read_back = finished_spec_sha(dest, &why);
  if (!read_back && !args.force) {
    std::cerr << "vsrun: --resume: " << why << " (use --force to replace the results)\n";
    return 2;
  }
  const std::string finished = read_back.value_or("");
  if (!finished.empty() && finished != sha && !args.force) {
    std::cerr << "vsrun: --resume: " << dest << " holds finished results of another spec (sha256 "
              << finished.substr(0, 12) << "..., this spec is " << sha.substr(0, 12)
              << "...); use --force to replace them\n";
    return 2;
  }
  const std::int64_t n_all = static_cast<std::int64_t>(plan.episodes.size());
  std::string err;
  if (!Journal::load(paths.journal, sha, n_all, journaled, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return 2;
  }
  for (auto it = journaled->begin(); it != journaled->end();)
    it = (!args.shard.owns(it->first) || plan.episodes[it->first].record) ? journaled->erase(it)
                                                                          : std::next(it);
  *journal = Journal::append_to(paths.journal, &err);
  if (!*journal) {
    std::cerr << "vsrun: " << err << '\n';
    return 1;
  }
  return 0;
}

// The LCM log of --lcm-log: created here (never through a link; an existing file only with
// --force), then written by LCM's file provider.
bool open_lcm_log(const std::string& path, bool force, std::string* url, std::string* error) {
  if (path.find_first_of("?&") != std::string::npos) {
    *error = "--lcm-log " + path + ": the path may not contain '?' or '&'";
    return false;
  }
  // O_NONBLOCK: a FIFO without a reader fails at once (ENXIO) instead of blocking open(); O_TRUNC
  // only once the file is known to be a regular one.
  const int fd = ::open(path.c_str(),
                        O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | (force ? 0 : O_EXCL),
                        0644);
  if (fd < 0) {
    *error = "--lcm-log " + path + ": " +
             (errno == EEXIST ? std::string("exists (use --force to replace it)")
              : errno == ELOOP ? std::string("is a symbolic link")
              : errno == ENXIO ? std::string("is not a regular file (a FIFO?)")
                               : std::strerror(errno));
    return false;
  }
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  const bool emptied = regular && ::ftruncate(fd, 0) == 0;
  const int truncate_errno = errno;
  ::close(fd);
  if (!regular) {
    *error = "--lcm-log " + path + ": is not a regular file (an LCM log is written to a file)";
    return false;
  }
  if (!emptied) {
    *error = "--lcm-log " + path + ": " + std::strerror(truncate_errno);
    return false;
  }
  std::error_code ec;
  *url = "file://" + fs::absolute(path, ec).string() + "?mode=w";
  return true;
}

// The files of a finished sweep, into the staging folder (its trajectories are there already:
// the sweep streamed them). Between files and between rows it stops once `stop` is set, and
// returns false: what it wrote is removed with the staging folder.
bool write_sweep_files(ResultsDir& dir, const spec::Spec& s, const SweepPlan& plan,
                       const SweepOutput& out, const Shard& shard, int threads,
                       const std::atomic<bool>* stop, std::vector<spec::Verdict>* verdicts) {
  const auto go_on = [stop] { return !(stop && stop->load()); };
  auto owned = [&](std::int64_t i) { return shard.owns(i); };
  bool ok = dir.write("episodes.csv", episodes_csv(plan.episodes, out.results, owned, threads, stop));
  if (const std::string poses = initial_poses_csv(s); ok && go_on() && !poses.empty())
    ok = dir.write("poses.csv", poses);
  if (ok && go_on() && shard.whole()) {
    std::ostringstream sum;
    write_summary_csv(sum, plan.episodes, out.results, nullptr, stop);
    ok = go_on() && dir.write("summary.csv", sum.str());
  }
  // Expectations are judged on the whole grid: sharded runs leave them to `vsrun merge`.
  if (ok && go_on() && shard.whole() && !s.servo().expect.empty()) {
    std::vector<spec::Verdict> v = spec::evaluate(s.servo().expect, episode_rows(plan, &out.results));
    ok = go_on() && dir.write("expectations.csv", expectations_csv(s.servo().expect, v));
    *verdicts = std::move(v);
  }
  return ok && go_on();
}

// What the terminal says after a run; the exit code (3 if an expectation failed).
int report_run(const spec::Spec& s, const SweepPlan& plan, const SweepOutput& out,
               const Shard& shard, const std::string& destination,
               const std::vector<spec::Verdict>& verdicts) {
  const std::int64_t n_all = static_cast<std::int64_t>(plan.episodes.size());
  std::int64_t n_owned = 0, successes = 0;
  for (std::int64_t i = 0; i < n_all; ++i)
    if (shard.owns(i)) {
      ++n_owned;
      successes += is_success(out.results[i].outcome);
    }
  std::cout << s.name << (shard.whole() ? "" : " shard " + shard.folder()) << ": " << n_owned
            << " episodes, " << successes << " successful, in " << out.wall_s << " s -> "
            << destination << "\n";
  const int failed = report_verdicts(s.name, verdicts);
  std::cout.flush();
  return failed ? 3 : 0;
}

// What identifies a run's results: the resolved spec, the code of its laws from outside the
// core, and the hash of both (manifest.json's spec_sha256; the journal is keyed by it).
struct SpecIdentity {
  std::string resolved;  // resolved_spec.yaml
  std::vector<LawCode> law_code;
  std::string sha;
};

SpecIdentity identify(const spec::Spec& s) {
  SpecIdentity id;
  id.resolved = spec::to_yaml_string(s);
  id.law_code = plugin_law_code(s);
  for (LawCode& c : python_law_code(s)) id.law_code.push_back(std::move(c));
  id.sha = spec_hash(id.resolved, id.law_code);
  return id;
}

// f(), unless a law throws in it (a bug in a law from outside the core): that ends the run with
// nothing written, no results and no journal to resume from (`discard_journal`); run_specs
// reports it (exit 1). Out of memory keeps the journal: the episodes it holds are sound.
template <class F>
auto unless_a_law_throws(const std::function<void()>& discard_journal, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    throw;
  } catch (...) {
    discard_journal();
    throw;
  }
}

// Who watches the sweep: the progress bar, the journal, and LCM telemetry (the spec's, or
// --lcm-log's file). Destroying it flushes the telemetry.
struct SweepObservers {
  FanOut fan;
  ProgressBar bar;
  JournalObserver journal;
  std::unique_ptr<SweepObserver> lcm;

  SweepObservers(const spec::Spec& s, const RunArgs& args, Journal* j,
                 const std::string& lcm_url)
      : journal(j) {
    if (args.progress) fan.add(&bar);
    fan.add(&journal);
#ifdef VS_HAVE_TELEMETRY
    if ((s.servo().telemetry.enabled || !lcm_url.empty()) && !args.no_telemetry) {
      std::string warning;
      telemetry::TelemetryConfig tc = telemetry::config_from_spec(s.servo().telemetry);
      if (!args.lcm_url.empty()) tc.url = args.lcm_url;
      if (!lcm_url.empty()) tc.url = lcm_url;
      if (const std::string ttl = telemetry::url_ttl(tc.url); !ttl.empty() && ttl != "0")
        std::cerr << "vsrun: warning: --lcm-url " << tc.url << ": ttl=" << ttl
                  << " sends telemetry off this machine (ttl=0 keeps it here)\n";
      lcm = telemetry::make_lcm_telemetry(tc, &warning);
      if (!warning.empty()) std::cerr << "vsrun: warning: " << warning << '\n';
      fan.add(lcm.get());
    }
#else
    (void)s;
    (void)lcm_url;
#endif
  }
  SweepObservers(const SweepObservers&) = delete;
  SweepObservers& operator=(const SweepObservers&) = delete;
};

// The sweep over the episodes this run owns and has not journaled, watched by the observers,
// its recorded trajectories streamed into `trajectory_folder`; returns once the telemetry is
// flushed.
SweepOutput run_owned_episodes(const spec::Spec& s, const RunArgs& args, const SweepPlan& plan,
                               const SpecIdentity& id,
                               const std::map<std::int64_t, EpisodeResult>& journaled,
                               Journal* journal, const std::string& lcm_url,
                               const std::string& trajectory_folder) {
  SweepObservers observers(s, args, journal, lcm_url);
  SweepRunOptions ro;
  ro.threads = args.threads;
  ro.stop = args.stop;
  ro.observer = &observers.fan;
  ro.name = s.name;
  ro.sha256 = id.sha;
  ro.select = [&](std::int64_t i) { return args.shard.owns(i) && !journaled.count(i); };
  ro.trajectory_folder = trajectory_folder;  // streamed into the staging folder
  return run_sweep(plan, ro);
}

// How much of the grid this run owns, and what it found before it started.
struct RunShare {
  std::int64_t n_all = 0;    // episodes of the whole grid
  std::int64_t n_owned = 0;  // episodes of this shard (all of them unsharded)
  std::int64_t resumed = 0;  // of those, taken from the journal
};

// manifest.json of a finished sweep; `files` is filled in by the caller, once every other file
// is written.
Manifest sweep_manifest(const spec::Spec& s, const RunArgs& args, const SpecIdentity& id,
                        const nlohmann::json& gains, const SweepOutput& out,
                        const RunShare& share, double tuning_s) {
  const int threads = std::min<int>(args.threads, std::max<std::int64_t>(1, share.n_owned));
  Manifest m;
  m.name = s.name;
  m.version = VS_VERSION;
  m.spec = spec::to_json(s);
  m.spec_sha256 = id.sha;
  m.law_code = id.law_code;
  m.target_points_m = manifest_target_points(spec::target_of(s.target));
  m.gains = gains;
  m.threads = threads;
  m.episodes = share.n_owned;
  m.iterations = out.iterations;
  m.resumed_episodes = share.resumed;
  m.wall_s = out.wall_s;
  const Shard& shard = args.shard;
  if (!shard.whole()) m.shard = Manifest::Shard{shard.index, shard.count, share.n_all};
  m.timings = {tuning_s, out.wall_s, out.wall_s > 0 ? out.done / out.wall_s : 0.0,
               out.iterations > 0 ? 1e6 * out.wall_s * threads / out.iterations : 0.0};
  return m;
}

// Writes a finished sweep's files and manifest into the staging folder and commits it;
// returns 0, or the exit code (nothing is committed once an interrupt has come).
int commit_sweep(ResultsDir& dir, const spec::Spec& s, const SweepPlan& plan,
                 const SweepOutput& out, const RunArgs& args, const SpecIdentity& id,
                 Manifest m, std::vector<spec::Verdict>* verdicts) {
  bool ok = write_sweep_files(dir, s, plan, out, args.shard, args.threads, args.stop, verdicts);
  ok = ok && dir.write("resolved_spec.yaml", id.resolved);
  m.files = dir.written();  // every file but the manifest itself, and the streamed trajectories
  for (const auto& [file, sha] : out.trajectory_files) m.files["trajectories/" + file] = sha;
  ok = ok && !interrupted(args) && dir.write("manifest.json", manifest_json(m));
  if (interrupted(args)) {
    std::cerr << "vsrun: interrupted while writing the results; none written. Finish with: "
              << "vsrun --resume (same spec and options)\n";
    return 130;
  }
  if (!ok || !dir.commit()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return 1;
  }
  return 0;
}

// 0 if the sweep ran every episode it owns; else, said why, the exit code: 1 if a trajectory
// file could not be written, 130 if it was interrupted (the journal stays for --resume).
int unfinished_sweep(const SweepOutput& out, const RunShare& share) {
  if (!out.trajectory_error.empty()) {
    std::cerr << "vsrun: " << out.trajectory_error << "; no results written (the journal "
              << "stays: vsrun --resume finishes the run)\n";
    return 1;
  }
  if (!out.interrupted) return 0;
  std::cerr << "vsrun: interrupted after " << out.done + share.resumed << " of " << share.n_owned
            << " episodes; no results written. Finish with: vsrun --resume (same spec and "
            << "options)\n";
  return 130;
}

// Why a results folder could not be started, as an exit code: 2 for what the user decides (a
// folder there without --force, a link or file in its place), 1 for what the system refused
// (permissions, a read-only or full file system): the run failed, the spec is fine.
int results_dir_exit_code(const std::string& error) {
  for (const char* usage : {"already exists", "symbolic link", "is not a folder"})
    if (error.find(usage) != std::string::npos) return 2;
  return 1;
}

// A sweep of episodes (or one shard of it), its lock held: journal, gains, sweep, files,
// commit, report.
int run_servo_study(const spec::Spec& s, const RunArgs& args, const StudyPaths& paths) {
  SweepPlan plan = make_plan(s);
  bind_external_laws(s, &plan);
  bind_python_laws(s, &plan);
  const SpecIdentity id = identify(s);
  const Shard& shard = args.shard;
  RunShare share;
  share.n_all = static_cast<std::int64_t>(plan.episodes.size());
  for (std::int64_t i = 0; i < share.n_all; ++i) share.n_owned += shard.owns(i);

  std::map<std::int64_t, EpisodeResult> journaled;
  std::unique_ptr<Journal> journal;
  if (const int rc = open_journal(s, args, paths, plan, id.sha, &journaled, &journal)) return rc;
  share.resumed = static_cast<std::int64_t>(journaled.size());
  if (journal && !args.quiet)
    std::cerr << "vsrun: resuming " << s.name << ": " << share.resumed << " of " << share.n_owned
              << " episodes already done\n";

  ResultsDir dir(paths.root, paths.folder, args.force || journal != nullptr);
  if (!dir.ok()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return results_dir_exit_code(dir.error());
  }
  std::string lcm_url, err;
  if (!args.lcm_log.empty() && !open_lcm_log(args.lcm_log, args.force, &lcm_url, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return 2;
  }
  if (!journal) journal = Journal::create(paths.journal, id.sha, share.n_all, &err);
  if (!journal) {
    std::cerr << "vsrun: " << err << '\n';
    return 1;
  }
  const std::function<void()> discard_journal = [&] {
    if (journal) journal->stop_syncing();
    journal.reset();
    std::error_code ec;
    fs::remove(paths.journal, ec);
  };

  const auto t0 = std::chrono::steady_clock::now();
  const nlohmann::json gains = unless_a_law_throws(
      discard_journal, [&] { return resolve_gains(s, &plan, args.threads, args.stop); });
  const double tuning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (interrupted(args)) {
    std::cerr << "vsrun: interrupted while tuning the gains; no results written\n";
    return 130;
  }

  SweepOutput out = unless_a_law_throws(discard_journal, [&] {
    return run_owned_episodes(s, args, plan, id, journaled, journal.get(), lcm_url,
                              (fs::path(dir.staging()) / "trajectories").string());
  });
  if (const int rc = unfinished_sweep(out, share)) return rc;
  // The results are written next, and the journal removed once they are in place.
  journal->stop_syncing();
  for (const auto& [id_, r] : journaled) out.results[id_] = r;

  std::vector<spec::Verdict> verdicts;
  const Manifest m = sweep_manifest(s, args, id, gains, out, share, tuning_s);
  if (const int rc = commit_sweep(dir, s, plan, out, args, id, m, &verdicts)) return rc;
  discard_journal();  // the results are in place: nothing is left to resume

  const int rc = report_run(s, plan, out, shard, dir.destination(), verdicts);
  if (shard.whole() && !args.no_plots &&
      draw_figures(dir.destination(), args.quiet, args.stop) == FiguresDrawn::kInterrupted)
    return 130;
  return rc;
}

// One study (or one shard of it): its lock, then the homography study or the sweep.
int run_one(const spec::Spec& s, const RunArgs& args) {
  // The homography study has no episodes to share out or journal: it runs whole, in one go.
  if (s.is_homography() && (!args.shard.whole() || args.resume)) {
    std::cerr << "vsrun: " << s.name << ": --" << (args.resume ? "resume" : "shard")
              << " is for servo studies; a homography study runs whole (run it without "
              << (args.resume ? "--resume, with --force to replace its results" : "--shard")
              << ")\n";
    return 2;
  }
  const StudyPaths paths = study_paths(s, args);
  // From the first check to the commit: a whole run excludes every other run of the study and
  // its merge, a shard every run of the whole study and of the same shard.
  SweepLock lock;
  std::string err;
  if (const SweepLock::Result r = lock.acquire(args.out_root, s.name, args.shard, &err);
      r != SweepLock::Result::kHeld) {
    std::cerr << "vsrun: " << err << '\n';
    return r == SweepLock::Result::kFailed ? 1 : 2;
  }
  if (const std::string problem = destination_problem(paths.study); !problem.empty()) {
    std::cerr << "vsrun: " << problem << '\n';
    return 2;
  }
  if (s.is_homography()) return run_homography_study_spec(s, args);
  return run_servo_study(s, args, paths);
}

}  // namespace

bool check_specs(const std::vector<std::string>& paths, const RunArgs& args) {
  std::vector<spec::Spec> specs;
  return parse_all(paths, args, &specs);
}

int validate_specs(const std::vector<std::string>& paths, const RunArgs& args) {
  std::vector<spec::Spec> specs;
  const bool ok = parse_all(paths, args, &specs);
  if (interrupted(args)) {
    std::cerr << "vsrun: interrupted while checking the specs\n";
    return 130;
  }
  if (!ok) return 2;
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const spec::Spec& s = specs[i];
    if (s.is_homography()) {
      // Each method estimates every pose x sigma x trial (homography/study.h).
      const std::int64_t cells = static_cast<std::int64_t>(s.task.magnitudes.values.size()) *
                                 static_cast<std::int64_t>(s.noise.sigma_px.values.size()) *
                                 s.noise.trials;
      std::cout << paths[i] << ": ok (0 episodes; homography study: " << cells
                << " noisy views per method)\n";
    } else {
      std::cout << paths[i] << ": ok (" << episode_count(s) << " episodes)\n";
    }
  }
  return 0;
}

int run_specs(const std::vector<std::string>& paths, const RunArgs& args) {
  std::vector<spec::Spec> specs;
  if (!parse_all(paths, args, &specs)) return 2;  // every spec is checked before any runs
  // A signal while the specs were read and checked: nothing has been created yet, so nothing
  // is (no results root, no journal).
  if (args.stop && args.stop->load()) {
    std::cerr << "vsrun: interrupted while checking the specs; nothing written\n";
    return 130;
  }
  // Two specs of one name would write one folder: refused before anything runs.
  std::map<std::string, std::string> seen;
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (auto [it, fresh] = seen.emplace(specs[i].name, paths[i]); !fresh) {
      std::cerr << "vsrun: " << paths[i] << " and " << it->second << " have the same name '"
                << specs[i].name << "' (one results folder): rename one of them\n";
      return 2;
    }
  if (!args.lcm_log.empty() && specs.size() > 1) {
    std::cerr << "vsrun: --lcm-log takes one spec (each run would replace the log)\n";
    return 2;
  }
  int worst = 0;
  for (const spec::Spec& s : specs) {
    int rc = 0;
    try {
      rc = run_one(s, args);
    } catch (const GainTuningError& e) {
      std::cerr << "vsrun: " << e.what() << "\nvsrun: " << s.name
                << ": stopped before the sweep; no results written\n";
      return 2;
    } catch (const std::bad_alloc&) {
      // Staging is removed as run_one unwinds; the journal stays for --resume.
      std::cerr << "vsrun: " << s.name << ": out of memory; no results written\n";
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "vsrun: " << s.name << ": run stopped, no results written:\n" << e.what() << '\n';
      return 1;
    }
    if (rc == 130 || rc == 2) return rc;
    worst = std::max(worst, rc);
  }
  return worst;
}

}  // namespace vs::cli
