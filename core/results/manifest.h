// manifest.json, the record a results folder keeps of how it was made: the resolved spec and its
// hash, the vsrun that ran it, the gains it used, its counts and timings, and the sha256 of every
// file written beside it. One struct, one writer (manifest_json), one reader (read_manifest):
// `vsrun SPEC`, `vsrun merge`, the homography study and `--resume` all go through them.
//
// The format is versioned (`manifest_version`): a reader refuses a manifest of another version
// rather than guess at it. docs/RESULTS.md describes the fields.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scene/target.h"

namespace vs {

// The code of a control law from outside the core that a spec names (a plugin's shared library,
// a Python law's module file): two runs whose law code differs are two different specs.
struct LawCode {
  std::string entry;   // the controllers entry's name
  std::string file;    // the file hashed, as found on this machine (informative only)
  std::string sha256;  // of the file's bytes
};

// The hash that identifies a spec: the sha256 of its resolved_spec.yaml bytes, and, when it names
// law code from outside the core, of those bytes followed by one line per law
// ("law <entry> <sha256>"), so that the same spec with other law code hashes differently.
std::string spec_hash(const std::string& resolved_yaml, const std::vector<LawCode>& law_code);

struct Manifest {
  static constexpr int kFormatVersion = 2;

  int manifest_version = kFormatVersion;
  std::string name;         // the spec's name (the results folder's)
  std::string version;      // of the vsrun that wrote it
  std::string study;        // "" for a sweep of episodes; "homography" for the homography study
  nlohmann::json spec;      // the resolved spec (spec::to_json)
  std::string spec_sha256;  // spec_hash(resolved_spec.yaml, law_code)
  std::vector<LawCode> law_code;
  // The target's points (target.points_m): the target frame (scene/target.h: the goal camera's
  // axes, origin spec.target.depth_m along its optical axis), metres, in the order of the
  // features (the paper's square's corners top-left, top-right, bottom-right, bottom-left).
  std::vector<std::array<double, 3>> target_points_m;
  // Sweeps: gains per controller entry ({source, gains, tuning_iterations}), the most threads
  // used, episodes in this folder (a shard's slice), iterations simulated, episodes taken from a
  // journal by --resume.
  nlohmann::json gains = nlohmann::json::object();
  int threads = 1;
  std::int64_t episodes = 0;
  std::int64_t iterations = 0;
  std::int64_t resumed_episodes = 0;
  std::int64_t calls = 0;  // homography study: estimation calls
  double wall_s = 0;
  struct Shard {
    int index = 0, count = 0;       // K of N
    std::int64_t grid_episodes = 0;  // the whole grid's episodes
  };
  std::optional<Shard> shard;  // set in a shard's folder only
  struct Timings {
    double gain_tuning_s = 0, sweep_s = 0, episodes_per_s = 0, us_per_iteration_per_thread = 0;
  } timings;
  // Every file written beside manifest.json, by its path relative to the folder: its sha256.
  std::map<std::string, std::string> files;
};

// A target's points as the manifest records them (target_points_m).
std::vector<std::array<double, 3>> manifest_target_points(const Target& target);

// The manifest as manifest.json's text (keys sorted, two-space indent, final newline).
std::string manifest_json(const Manifest& m);

// Reads manifest.json's text; false with "<label>: why" when it is not JSON, a field has the
// wrong type, a required field is missing, or manifest_version is not kFormatVersion.
bool read_manifest(const std::string& text, const std::string& label, Manifest* out,
                   std::string* error);

}  // namespace vs
