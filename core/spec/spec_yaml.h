// The spec's front door: YAML text -> validated vs::spec::Spec, and Spec -> YAML / JSON with
// every default filled in (the manifest's "resolved spec").
//
// Every field's YAML key, default and check live together in one visitor per struct in
// spec_yaml.cpp (in the manner of Drake's yaml serialization); the same visitor drives the
// reader (YAML -> struct) and the writer (struct -> YAML/JSON). docs/SPEC.md lists every key.
//
// These functions never throw: a YAML syntax error, an unreadable file or a bad value all come
// back as SpecErrors, as many as can be found in one pass.
#pragma once

#include <optional>
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "camera/lens.h"
#include "scene/task.h"
#include "spec/spec.h"

namespace vs::spec {

struct SpecError {
  std::string file;      // the spec's file name, or "--set" for a command-line override
  int line = 0;          // 1-based; 0 when the error has no position (unreadable file)
  int column = 0;        // 1-based; for "--set" the column within "key.path=value"
  std::string key_path;  // e.g. "noise.sigma_px.step", "record[1].controller"; "" for the file
  std::string message;   // what is wrong, e.g. "unknown key 'trails', did you mean 'trials'?"
  std::string expected;  // what would be right, e.g. "an integer >= 1"; may be empty
  // "file:line:column: key.path: message (expected ...)"; the parts that are empty are left out.
  std::string str() const;
};

struct ParseResult {
  std::optional<Spec> spec;       // set if and only if errors is empty
  std::vector<SpecError> errors;  // sorted by file position ("--set" errors last)
};

// Reads and validates a spec. `overrides` are "key.path=value" strings (vsrun --set); the value
// is parsed as YAML and replaces (or adds) the node at key.path before validation, so it is
// checked exactly like the file. A path may index a list: "record[0].trial=[1, 2]".
ParseResult parse_spec_file(const std::string& path, const std::vector<std::string>& overrides = {});
ParseResult parse_spec_string(const std::string& yaml_text, const std::string& filename,
                              const std::vector<std::string>& overrides = {});

// The fully resolved spec (every key, defaults filled in; grids as explicit value lists), in a
// form that parse_spec_string reads back to an equal Spec.
YAML::Node to_yaml(const Spec& spec);
std::string to_yaml_string(const Spec& spec);
nlohmann::json to_json(const Spec& spec);

// The true camera of a spec's camera: section (the controllers' belief of it is
// sweep/plant_factory.h's believed_intrinsics_of): the intrinsics, and the lens with the
// distortion and the undistort flag. The one conversion; validation and the runtime use it.
Intrinsics intrinsics_of(const CameraSpec& c);
Lens lens_of(const CameraSpec& c);

// The initial poses of a spec of task kind random_pose: task.count poses drawn from
// task.distribution (degrees to radians) with the stream random_pose_seed(seed), each redrawn
// until the camera sees the whole target (target_in_view with the spec's true lens and target).
// The one place they are drawn: validation (which refuses a spec whose draws cannot complete)
// and make_plan both call it.
RandomPoses random_poses_of(const Spec& spec);

// The target of a validated spec's target: (scene/target.h): the paper's square, or its points.
Target target_of(const TargetSpec& t);

// The degrees of freedom [Tx, Ty, Tz, wx, wy, wz] the spec's task displaces the camera in (none
// when every magnitude is 0): a gain of 0 there, written or left by `gains: auto`, would leave
// the camera still and count its stall as 'steady', a success.
std::array<bool, 6> dofs_the_task_displaces(const Spec& s);

// Formats a double with the fewest significant digits that read back to the same value
// ("0.1", not "0.10000000000000001"). Used for YAML output and in error messages.
std::string format_number(double v);

}  // namespace vs::spec
