// vsrun suite NAME --law ENTRY... [--option name.key=value]... [--out DIR] [--threads N] [--force]
// vsrun suite --list
//   Runs a named suite (specs/suites/NAME.yaml, or a suite file's path) for the laws given beside
//   the five built-in laws into <out>/NAME/ (runs/<spec name>/: ordinary results folders;
//   cards/<law>/card.json, card.md, card.html; leaderboard.md, .html), written whole or not at
//   all. Exit 0 done; 1 a run or the cards failed; 2 usage, suite or law error (nothing written);
//   130/143 interrupted.
#include <cstdlib>
#include <memory>
#include <thread>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "card.h"
#include "child_process.h"
#include "control/controller.h"
#include "results/results_dir.h"
#include "run.h"
#include "spec/did_you_mean.h"
#include "spec/spec_yaml.h"
#include "subcommands.h"
#include "sweep/sweep.h"
#include "suite.h"

namespace fs = std::filesystem;

namespace vs::cli {
namespace {

struct SuiteArgs {
  std::string name;
  std::vector<std::string> laws, options;
  std::string out = "results";
  int threads = 1;
  bool force = false, list = false, quiet = false;
};

// The suites' folder: specs/suites of the source tree, or $VSBENCH_SUITES (a copy elsewhere,
// with its digests.txt).
std::string suites_dir() {
  const char* env = std::getenv("VSBENCH_SUITES");
  return env && *env ? std::string(env) : std::string(VS_SOURCE_DIR) + "/specs/suites";
}
std::string digests_file() { return suites_dir() + "/digests.txt"; }

std::vector<std::string> known_suites() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(suites_dir(), ec))
    if (e.is_regular_file() && e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The suite file NAME stands for: a path to a .yaml file, or specs/suites/NAME.yaml.
bool find_suite(const std::string& name, std::string* path, std::string* error) {
  std::error_code ec;
  if (name.size() > 5 && name.substr(name.size() - 5) == ".yaml" && fs::is_regular_file(name, ec)) {
    *path = name;
    return true;
  }
  const std::vector<std::string> names = known_suites();
  if (std::find(names.begin(), names.end(), name) != names.end()) {
    *path = suites_dir() + "/" + name + ".yaml";
    return true;
  }
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  const std::string near = spec::did_you_mean(name, names);
  *error = "no suite '" + name + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)") +
           "; the suites are " + known + " (vsrun suite --list), or give a suite file's path";
  return false;
}

// The suite, read and checked against its stored digest; false with the messages printed.
bool load_suite(const std::string& path, Suite* s, std::string* digest) {
  std::vector<std::string> errors;
  if (!read_suite(path, s, &errors)) {
    for (const std::string& e : errors) std::cerr << "vsrun: " << e << '\n';
    return false;
  }
  std::string err;
  if (!suite_digest(*s, digest, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return false;
  }
  return true;
}

// The --set overrides of one run for the given laws.
bool run_overrides(const Suite& s, const SuiteRun& r, const std::vector<LawArg>& laws,
                   std::vector<std::string>* sets, std::string* error) {
  std::string flow;
  if (!suite_controllers(s, r, laws, &flow, error)) return false;
  *sets = s.sets;
  sets->insert(sets->end(), r.sets.begin(), r.sets.end());
  sets->push_back("controllers=" + flow);
  return true;
}

// Every run's spec, parsed with its overrides: the errors printed; the names and episode counts.
bool parse_runs(const Suite& s, const std::vector<LawArg>& laws, std::vector<std::vector<std::string>>* sets,
                std::vector<std::string>* names, std::int64_t* episodes) {
  bool ok = true;
  std::map<std::string, std::string> seen;
  *episodes = 0;
  for (const SuiteRun& r : s.runs) {
    std::vector<std::string> o;
    std::string err;
    if (!run_overrides(s, r, laws, &o, &err)) {
      std::cerr << "vsrun: " << r.where << ": " << err << '\n';
      ok = false;
      continue;
    }
    const spec::ParseResult p = spec::parse_spec_file(r.spec_path, o);
    for (const auto& e : p.errors) std::cerr << "vsrun: " << r.where << ": " << e.str() << '\n';
    if (!p.spec || !p.errors.empty()) {
      ok = false;
      break;  // a law's error would repeat for every run
    }
    if (auto [it, fresh] = seen.emplace(p.spec->name, r.where); !fresh) {
      std::cerr << "vsrun: " << r.where << ": the run is named '" << p.spec->name << "' as the one at "
                << it->second << " (one results folder): give it name=... in its set\n";
      ok = false;
    }
    names->push_back(p.spec->name);
    sets->push_back(std::move(o));
    *episodes += p.spec->is_servo() ? episode_count(*p.spec) : 0;
  }
  return ok;
}

int list_suites() {
  int rc = 0;
  for (const std::string& name : known_suites()) {
    Suite s;
    std::string digest;
    if (!load_suite(suites_dir() + "/" + name + ".yaml", &s, &digest)) {
      rc = 1;
      continue;
    }
    std::vector<std::vector<std::string>> sets;
    std::vector<std::string> names;
    std::int64_t episodes = 0;
    if (!parse_runs(s, {}, &sets, &names, &episodes)) rc = 1;
    const std::string stored = stored_suite_digest(digests_file(), s.name, s.version);
    const bool same = stored == digest;
    if (!same) rc = 1;
    std::cout << s.name << "  version " << s.version << "  " << s.runs.size() << " runs, " << episodes
              << " episodes for the five built-in laws  digest " << digest.substr(0, 16)
              << (same ? "" : stored.empty() ? "  NOT RECORDED" : "  CHANGED") << "\n    "
              << s.description << '\n';
    if (!same)
      std::cerr << "vsrun: suite " << s.name << " version " << s.version << ": its content "
                << (stored.empty() ? "has no digest recorded" : "differs from the one recorded for this version")
                << " in " << digests_file() << " (" << digest << "): give the suite a new version "
                << "and record '" << s.name << " <version> " << digest << "' there\n";
  }
  return rc;
}

std::string source_commit() {
  std::string out;
  ChildOptions o;
  o.search_path = true;
  o.stdout_text = &out;
  const ChildStatus st =
      run_child({"git", "-C", VS_SOURCE_DIR, "rev-parse", "--short=12", "HEAD"}, o);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return st.ok() && !out.empty() ? out : "unknown";
}

bool read_text(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *text = s.str();
  return true;
}

// The runs' results read back for the cards.
bool read_runs(const Suite& s, const std::vector<std::string>& names, const std::string& root,
               std::vector<CardRun>* runs, std::string* error) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    CardRun r;
    r.name = names[i];
    r.spec = s.runs[i].spec;
    const std::string folder = (fs::path(root) / names[i]).string();
    std::string text;
    if (!read_text(folder + "/episodes.csv", &text) ||
        !parse_episode_table(text, folder + "/episodes.csv", &r.episodes, error))
      return false;
    if (!read_text(folder + "/manifest.json", &text)) {
      *error = folder + "/manifest.json: cannot read";
      return false;
    }
    r.manifest = nlohmann::json::parse(text, nullptr, false);
    runs->push_back(std::move(r));
  }
  return true;
}

const char* kind_word(LawArg::Kind k) {
  switch (k) {
    case LawArg::Kind::kBuiltin: return "builtin";
    case LawArg::Kind::kVariant: return "variant";
    case LawArg::Kind::kPython: return "python";
    case LawArg::Kind::kPlugin: return "plugin";
  }
  return "builtin";
}

// vsplot's card drawing (cli/vsplot_lib/card.py) on the suite folder; false when it failed.
bool draw_cards(const std::string& folder, bool quiet, const std::atomic<bool>* stop) {
  const char* env = std::getenv("VSPLOT");
  std::vector<std::string> argv;
  if (env && *env) argv = {env};
  else argv = {std::string(VS_SOURCE_DIR) + "/.venv/bin/python", std::string(VS_SOURCE_DIR) + "/cli/vsplot"};
  argv.insert(argv.end(), {"card", folder});
  if (quiet) argv.push_back("-q");
  ChildOptions o;
  o.stop = stop;
  const ChildStatus st = run_child(argv, o);
  if (!st.ok()) std::cerr << "vsrun: vsplot card: " << st.text() << '\n';
  return st.ok();
}

// The cards into the staging folder: card.json per law, then vsplot's pages.
int write_cards(ResultsDir& dir, const Suite& s, const std::string& digest,
                const std::vector<LawArg>& laws, const std::vector<std::string>& names, bool quiet,
                const std::atomic<bool>* stop) {
  CardInputs in;
  in.suite = s.name;
  in.suite_version = s.version;
  in.suite_digest = digest;
  in.vsbench_version = VS_VERSION;
  in.vsbench_commit = source_commit();
  std::string err;
  if (!read_runs(s, names, (fs::path(dir.staging()) / "runs").string(), &in.runs, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return 1;
  }
  for (const std::string& b : controller_names()) in.laws.push_back({b, "", "builtin"});
  for (const LawArg& l : laws)
    if (l.kind != LawArg::Kind::kBuiltin) in.laws.push_back({l.name, l.given, kind_word(l.kind)});
  for (const CardLaw& l : in.laws)
    if (!dir.write("cards/" + l.name + "/card.json", card_json(in, l.name).dump(2) + "\n")) {
      std::cerr << "vsrun: " << dir.error() << '\n';
      return 1;
    }
  if (!draw_cards(dir.staging(), quiet, stop)) {
    if (stop && stop->load()) return 130;
    std::cerr << "vsrun: the cards' pages could not be drawn (vsplot card failed; run ./vs setup)\n";
    return 1;
  }
  return 0;
}

int run_suite(const SuiteArgs& a, const std::atomic<bool>* stop) {
  std::string path, err;
  if (!find_suite(a.name, &path, &err)) {
    std::cerr << "vsrun: " << err << '\n';
    return 2;
  }
  Suite s;
  std::string digest;
  if (!load_suite(path, &s, &digest)) return 2;
  const std::string stored = stored_suite_digest(digests_file(), s.name, s.version);
  std::error_code ec;
  if (fs::equivalent(fs::path(path).parent_path(), suites_dir(), ec) && stored != digest) {
    std::cerr << "vsrun: suite " << s.name << " version " << s.version << " is not the one recorded "
              << "for that version (vsrun suite --list): give it a new version\n";
    return 2;
  }
  std::vector<LawArg> laws;
  std::vector<std::string> errors;
  if (!parse_law_args(a.laws, a.options, &laws, &errors)) {
    for (const std::string& e : errors) std::cerr << "vsrun: " << e << '\n';
    return 2;
  }
  std::vector<std::vector<std::string>> sets;
  std::vector<std::string> names;
  std::int64_t episodes = 0;
  if (!parse_runs(s, laws, &sets, &names, &episodes)) return 2;
  RunArgs run;
  run.threads = a.threads;
  run.quiet = true;
  run.no_plots = true;
  run.no_telemetry = true;
  run.stop = stop;
  for (std::size_t i = 0; i < s.runs.size(); ++i) {  // laws from outside the core load and import
    run.overrides = sets[i];
    if (!check_specs({s.runs[i].spec_path}, run)) return 2;
  }
  ResultsDir dir(a.out, s.name, a.force);
  if (!dir.ok()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return 2;
  }
  run.out_root = (fs::path(dir.staging()) / "runs").string();
  if (!a.quiet)
    std::cerr << "vsrun: suite " << s.name << " version " << s.version << ": " << s.runs.size()
              << " runs, " << episodes << " episodes\n";
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    run.overrides = sets[i];
    const int rc = run_specs({s.runs[i].spec_path}, run);
    if (rc != 0 && rc != 3) return rc;  // 3: a finding of the paper failed, reported
  }
  if (const int rc = write_cards(dir, s, digest, laws, names, a.quiet, stop)) return rc;
  if (stop && stop->load()) return 130;
  if (!dir.commit()) {
    std::cerr << "vsrun: " << dir.error() << '\n';
    return 1;
  }
  std::cout << "suite " << s.name << " version " << s.version << ": cards in "
            << (fs::path(dir.destination()) / "cards").string() << ", leaderboard "
            << (fs::path(dir.destination()) / "leaderboard.md").string() << '\n';
  return 0;
}

}  // namespace

Subcommand add_suite_command(CLI::App& parent, const std::atomic<bool>* stop) {
  auto* app = parent.add_subcommand("suite", "run a named suite for your laws and write a card per law");
  auto a = std::make_shared<SuiteArgs>();
  a->threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app->add_option("name", a->name, "the suite (vsrun suite --list), or a suite file");
  app->add_option("--law", a->laws,
                  "a law to benchmark: a built-in law, name=<built-in law>, name=file.py:Class or "
                  "name=lib.so (repeatable)");
  app->add_option("--option", a->options, "an option of a law given: name.key=value (repeatable)");
  app->add_option("--out", a->out, "results root: <out>/<suite>/ is written")->capture_default_str();
  app->add_option("--threads,-j", a->threads, "worker threads")->check(CLI::PositiveNumber);
  app->add_flag("--force", a->force, "replace an existing <out>/<suite>/");
  app->add_flag("--list", a->list, "name the suites, their versions and sizes");
  app->add_flag("--quiet,-q", a->quiet, "say less");
  return {app, [a, stop] {
            if (a->list) return list_suites();
            if (a->name.empty()) {
              std::cerr << "vsrun suite: give a suite (vsrun suite --list) and --law ENTRY\n";
              return 2;
            }
            return run_suite(*a, stop);
          }};
}

}  // namespace vs::cli
