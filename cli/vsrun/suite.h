// `vsrun suite`: named, versioned sets of ordinary specs (specs/suites/*.yaml), run for the laws
// given beside the five built-in ones, and a benchmark card per law (card.h).
//
// A suite file is not a spec: it names the specs it runs and the --set overrides for each.
//
//   suite: {name: quick, version: 1}      # the file is <name>.yaml
//   description: "..."
//   controllers: builtin                  # builtin (default): the five laws; spec: each spec's own
//   set: ["noise.trials=10"]              # --set overrides for every run, before its own
//   runs:
//     - spec: ../paper/sec4_1_optical_axis_rotation_noise.yaml   # relative to the suite file
//       set: [name=quick_optical_axis_rotation]
//
// The suite's digest is the sha256 of the suite file's bytes and of every spec file it names
// (each after its path as written): specs/suites/digests.txt records it per name and version,
// so that a change of content without a new version is found (`vsrun suite --list`).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vs::cli {

struct SuiteRun {
  std::string spec;               // as written in the suite file
  std::string spec_path;          // resolved against the suite file's folder
  std::vector<std::string> sets;  // --set overrides of this run
  std::string where;              // "file:line:column" of the entry, for messages
};

struct Suite {
  std::string file;  // the suite file's path
  std::string name;
  int version = 0;
  std::string description;
  bool spec_controllers = false;  // controllers: spec
  std::vector<std::string> sets;  // for every run
  std::vector<SuiteRun> runs;
};

// Reads a suite file; false with "file:line:column: key: what is wrong (expected)" errors.
bool read_suite(const std::string& path, Suite* out, std::vector<std::string>* errors);

// The sha256 of the suite file and of every spec file it names; false with the reason when a
// file cannot be read.
bool suite_digest(const Suite& s, std::string* hex, std::string* error);

// The digest stored for `name` `version` in `digests_file` ("name version sha256" lines, #
// comments): "" when none is stored.
std::string stored_suite_digest(const std::string& digests_file, const std::string& name,
                                int version);

// A law given with --law: a built-in law (`ibvs`), a variant `name=<built-in>`, a Python class
// `name=path.py:Class` or a plugin `name=lib.so`, with its --option name.key=value options.
struct LawArg {
  enum class Kind { kBuiltin, kVariant, kPython, kPlugin };
  Kind kind = Kind::kBuiltin;
  std::string name;    // the controller entry's name (episodes.csv, the card's folder)
  std::string target;  // the built-in law, or the Python entry / plugin path (made absolute)
  std::vector<std::pair<std::string, std::string>> options;  // key, YAML value as given
  std::string given;   // the --law text
};

// Parses --law texts and --option texts; false with one message per bad argument.
bool parse_law_args(const std::vector<std::string>& laws, const std::vector<std::string>& options,
                    std::vector<LawArg>* out, std::vector<std::string>* errors);

// The controllers a run of the suite gets, as a YAML flow sequence for --set controllers=...:
// the five built-in laws (or the spec's own entries, read from `spec_path`, with
// `controllers: spec`), then the laws given. False with the reason when the spec's controllers
// cannot be read.
bool suite_controllers(const Suite& s, const SuiteRun& r, const std::vector<LawArg>& laws,
                       std::string* flow, std::string* error);

}  // namespace vs::cli
