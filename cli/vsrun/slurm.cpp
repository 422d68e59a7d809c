// vsrun slurm SPEC --tasks N: one sweep as a Slurm job array of N shards plus a merge job that
// runs once every shard succeeded (--dependency=afterok:<array job id>). Writes
// OUT/<name>.slurm/{spec.yaml, array.sbatch, merge.sbatch, logs/}, prints the sbatch commands,
// and with --submit submits both jobs.
//   exit 0 written (and submitted); 1 sbatch failed; 2 usage or spec error (nothing written).
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "child_process.h"
#include "results/file_io.h"
#include "results/results_dir.h"
#include "spec/spec_yaml.h"
#include "subcommands.h"
#include "sweep/sweep.h"

namespace fs = std::filesystem;

namespace vs::cli {

namespace {

struct SlurmArgs {
  std::string spec;
  int tasks = 0;
  std::string partition;
  std::string time;
  int cpus = 1;
  std::string out_root = "results";
  bool submit = false;
  bool no_plots = false;
  std::vector<std::string> overrides;
};

// Single-quoted for sh: 'it'\''s'.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string self_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("vsrun") : p.string();
}

// Never through a link: a planted OUT/<name>.slurm/array.sbatch -> ~/.bashrc is refused.
bool write_text(const fs::path& p, const std::string& text, bool executable) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC,
                        executable ? 0755 : 0644);
  if (fd < 0) return false;
  if (!write_all(fd, text)) {
    const int e = errno;
    ::close(fd);
    errno = e;
    return false;
  }
  return ::close(fd) == 0;
}

// Runs argv (no shell, argv[0] looked up on PATH), returning its exit status and what it
// printed on stdout.
int run_capture(const std::vector<std::string>& argv, std::string* out) {
  ChildOptions options;
  options.search_path = true;
  options.stdout_text = out;
  const ChildStatus status = run_child(argv, options);
  if (status.kind == ChildStatus::Kind::kNotStarted)
    std::cerr << "vsrun: cannot run " << status.error << '\n';
  return status.kind == ChildStatus::Kind::kExited      ? status.code
         : status.kind == ChildStatus::Kind::kSignalled ? 128 + status.code
                                                        : 127;
}

// `sbatch --parsable` prints "<job id>" or "<job id>;<cluster>".
bool parse_job_id(const std::string& text, std::string* id) {
  std::string s = text.substr(0, text.find_first_of(";\n"));
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *id = s;
  return true;
}

// A value of an #SBATCH line, in double quotes with '"' and '\\' escaped by a backslash, as
// sbatch reads its script's options (quotes group, a backslash escapes, an unquoted '#' starts
// a comment): one argument whatever it holds but a line end (script_value_problem()).
std::string sbatch_value(const std::string& v) {
  std::string q = "\"";
  for (const char c : v) q += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return q + "\"";
}

std::string header_lines(const SlurmArgs& a) {
  std::string h;
  if (!a.partition.empty()) h += "#SBATCH --partition=" + sbatch_value(a.partition) + "\n";
  if (!a.time.empty()) h += "#SBATCH --time=" + sbatch_value(a.time) + "\n";
  return h;
}

// Why `value` (of option `what`) cannot be written into a job script, or "": a newline or any
// other control character would end the line it is on (an #SBATCH line, a comment) and start
// a command.
std::string script_value_problem(const std::string& what, const std::string& value) {
  for (const char c : value) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      return what + " holds a control character (byte " + std::to_string(u) +
             "), which cannot be written into a job script";
  }
  return "";
}

// Where vsrun slurm writes: the job scripts and logs in results/<name>.slurm/, the results in
// results/<name>/.
struct SlurmPaths {
  fs::path out, dir, results;
  fs::path spec_copy() const { return dir / "spec.yaml"; }
  fs::path array() const { return dir / "array.sbatch"; }
  fs::path merge() const { return dir / "merge.sbatch"; }
};

// The array job: shard K of N per array task, each on the copy of the resolved spec.
std::string array_script(const SlurmArgs& a, const spec::Spec& s, std::int64_t episodes,
                         const SlurmPaths& p) {
  const fs::path& dir = p.dir;
  const fs::path spec_copy = p.spec_copy();
  const fs::path& out = p.out;
  const std::string vsrun = self_path();
  const std::string threads = std::to_string(a.cpus);
  return
      "#!/bin/bash\n"
      "# vsbench sweep '" + s.name + "': " + std::to_string(episodes) + " episodes in " +
      std::to_string(a.tasks) + " shards, one per array task (written by vsrun slurm).\n"
      "#SBATCH --job-name=vs-" + s.name + "\n"
      "#SBATCH --array=1-" + std::to_string(a.tasks) + "\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=" + threads + "\n" + header_lines(a) +
      "#SBATCH --output=" + sbatch_value((dir / "logs" / "shard-%a.out").string()) + "\n"
      "set -euo pipefail\n"
      "# Shard K of " + std::to_string(a.tasks) + " with K = the array index. N is written here rather than\n"
      "# taken from the array (--shard slurm) so that resubmitting some tasks, e.g.\n"
      "#   sbatch --array=3,7 " + (dir / "array.sbatch").string() + "\n"
      "# reruns exactly those shards. --resume: a requeued task continues from its journal\n"
      "# (--force: a task that has none starts over, replacing its own shard folder).\n"
      "exec " + quote(vsrun) + " " + quote(spec_copy.string()) + " --shard \"${SLURM_ARRAY_TASK_ID}/" +
      std::to_string(a.tasks) + "\" --out " +
      quote(out.string()) + " --threads " + threads +
      " --resume --force --quiet --no-plots --no-telemetry\n";
}

// The merge job, run once every array task succeeded.
std::string merge_script(const SlurmArgs& a, const spec::Spec& s, const SlurmPaths& p) {
  const fs::path& dir = p.dir;
  const fs::path& results = p.results;
  const std::string vsrun = self_path();
  return
      "#!/bin/bash\n"
      "# Merges the shards of '" + s.name + "' once every array task succeeded (submitted with\n"
      "# --dependency=afterok:<array job id>).\n"
      "#SBATCH --job-name=vs-" + s.name + "-merge\n"
      "#SBATCH --ntasks=1\n"
      "#SBATCH --cpus-per-task=1\n" + header_lines(a) +
      "#SBATCH --output=" + sbatch_value((dir / "logs" / "merge.out").string()) + "\n"
      "set -euo pipefail\n"
      "exec " + quote(vsrun) + " merge " + quote(results.string()) + " --force" +
      (a.no_plots ? " --no-plots" : "") + "\n";
}

// Shards of an earlier sharding with another N would make the merge refuse to mix them.
void warn_other_shardings(const SlurmArgs& a, const fs::path& results) {
  std::error_code ec;
  if (fs::is_directory(results / "shards", ec))
    for (const auto& e : fs::directory_iterator(results / "shards", ec)) {
      const std::string f = e.path().filename().string();
      const std::string suffix = "-of-" + std::to_string(a.tasks);
      if (f[0] != '.' && (f.size() < suffix.size() ||
                          f.compare(f.size() - suffix.size(), suffix.size(), suffix) != 0)) {
        std::cerr << "vsrun: warning: " << (results / "shards" / f).string()
                  << " is from another sharding; remove it, or the merge will refuse to mix them\n";
        break;
      }
    }
}

// sbatch the array, then the merge after it (the array is cancelled if the merge cannot be
// submitted).
int submit(const SlurmArgs& a, const SlurmPaths& p) {
  const fs::path array_path = p.array(), merge_path = p.merge();
  const fs::path& dir = p.dir;
  const fs::path& results = p.results;
  std::string text, array_id, merge_id;
  int rc = run_capture({"sbatch", "--parsable", array_path.string()}, &text);
  if (rc != 0 || !parse_job_id(text, &array_id)) {
    std::cerr << "vsrun: sbatch " << array_path.string() << " failed (exit " << rc
              << (text.empty() ? "" : ", printed '" + text.substr(0, text.find('\n')) + "'")
              << ")\n";
    return 1;
  }
  text.clear();
  rc = run_capture({"sbatch", "--parsable", "--dependency=afterok:" + array_id, merge_path.string()},
                   &text);
  if (rc != 0 || !parse_job_id(text, &merge_id)) {
    std::cerr << "vsrun: sbatch " << merge_path.string() << " failed (exit " << rc
              << "); cancelling the array job " << array_id << '\n';
    std::string ignored;
    run_capture({"scancel", array_id}, &ignored);
    return 1;
  }
  std::cout << "submitted array job " << array_id << " (" << a.tasks << " tasks) and merge job "
            << merge_id << " (after every task succeeds); results: " << results.string()
            << "/, logs: " << (dir / "logs").string() << "/\n";
  return 0;
}

int run_slurm(const SlurmArgs& a) {
  spec::ParseResult r = spec::parse_spec_file(a.spec, a.overrides);
  for (const auto& e : r.errors) std::cerr << e.str() << '\n';
  if (!r.spec || !r.errors.empty()) return 2;
  const spec::Spec& s = *r.spec;
  if (s.is_homography()) {
    std::cerr << "vsrun: slurm: " << s.name << " is a homography study, which runs whole "
              << "(no episodes to shard): run it with vsrun " << a.spec << '\n';
    return 2;
  }
  const std::int64_t episodes = episode_count(s);

  std::error_code ec;
  SlurmPaths p;
  // Resolved as the kernel resolves it (links, then `..`), as vsrun merge resolves it.
  p.out = fs::weakly_canonical(fs::absolute(a.out_root, ec), ec);
  p.dir = p.out / (s.name + ".slurm");
  p.results = p.out / s.name;
  for (const auto& [what, value] :
       {std::pair<std::string, std::string>{"--partition", a.partition}, {"--time", a.time},
        {"--out", p.out.string()}, {"vsrun's own path", self_path()}})
    if (const std::string problem = script_value_problem(what, value); !problem.empty()) {
      std::cerr << "vsrun: slurm: " << problem << '\n';
      return 2;
    }
  for (const fs::path& f : {p.dir, p.dir / "logs", p.results})
    if (const std::string problem = destination_problem(f.string()); !problem.empty()) {
      std::cerr << "vsrun: " << problem << '\n';
      return 2;
    }
  fs::create_directories(p.dir / "logs", ec);
  if (ec) {
    std::cerr << "vsrun: cannot create " << p.dir.string() << ": " << ec.message() << '\n';
    return 2;
  }
  // Every task runs this copy of the resolved spec (overrides applied), so all shards see the
  // same spec even if the original file changes while the array waits in the queue.
  if (!write_text(p.spec_copy(), spec::to_yaml_string(s), false) ||
      !write_text(p.array(), array_script(a, s, episodes, p), true) ||
      !write_text(p.merge(), merge_script(a, s, p), true)) {
    std::cerr << "vsrun: cannot write the job scripts in " << p.dir.string() << ": "
              << std::strerror(errno) << '\n';
    return 1;
  }
  warn_other_shardings(a, p.results);
  if (a.tasks > episodes)
    std::cerr << "vsrun: note: " << a.tasks << " tasks for " << episodes
              << " episodes: some shards will be empty\n";

  std::cout << "wrote " << p.array().string() << " and " << p.merge().string() << "\n";
  if (!a.submit) {
    std::cout << "submit with:\n"
              << "  jid=$(sbatch --parsable " << quote(p.array().string()) << ")\n"
              << "  sbatch --dependency=afterok:${jid%%;*} " << quote(p.merge().string()) << "\n";
    return 0;
  }
  return submit(a, p);
}

}  // namespace

Subcommand add_slurm_command(CLI::App& parent) {
  auto args = std::make_shared<SlurmArgs>();
  CLI::App* app = parent.add_subcommand(
      "slurm", "write (and with --submit, submit) a Slurm job array running SPEC in N shards, "
               "and a merge job after it");
  app->add_option("spec", args->spec, "spec file (YAML)")->required()->check(CLI::ExistingFile);
  app->add_option("--tasks,-n", args->tasks, "array tasks = shards")
      ->required()
      ->check(CLI::Range(1, 1000000));
  app->add_option("--partition,-p", args->partition, "Slurm partition (default: the cluster's)");
  app->add_option("--time,-t", args->time, "time limit per task, e.g. 00:30:00");
  app->add_option("--cpus,-c", args->cpus, "CPUs per task (= vsrun --threads)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app->add_option("--out", args->out_root, "results root folder (shared by the nodes)")
      ->capture_default_str();
  app->add_option("--set", args->overrides, "override a spec field: key.path=value (repeatable)");
  app->add_flag("--no-plots", args->no_plots, "the merge job draws no figures");
  app->add_flag("--submit", args->submit, "submit the jobs with sbatch");
  return {app, [args] { return run_slurm(*args); }};
}

}  // namespace vs::cli
