// The checks of a spec across its fields, once every key is read: what the servo loop, the
// work cell, the task, the target, the camera and the selections can run together (each error
// at the key that decides it). Internal to the spec module; spec_yaml.cpp runs them after
// reading, the visitors there check each key alone.
#pragma once

#include "scene/task.h"
#include "spec/spec.h"
#include "spec/yaml_context.h"

namespace vs::spec::detail {

// The task kinds whose magnitudes are implied: the pose indices 0..N-1.
inline bool indexes_poses(TaskKind k) {
  return k == TaskKind::kPoses || k == TaskKind::kRandomPose;
}

// A depth mode as the spec writes it (spec_yaml.cpp's table of names).
std::string depth_word(DepthMode m);

// Every check across fields; the work cell's defaults for the camera and target are filled in
// on the way (section 3.5).
void check_spec(Context* ctx, Spec* s);

// The initial poses of a task of kind random_pose (spec_yaml.h random_poses_of): drawn once per
// process for a spec, and shared.
RandomPoses draw_spec_poses(const Spec& s);
// How many times this process has drawn random poses for draw_spec_poses (a test's view).
int spec_pose_draws();

}  // namespace vs::spec::detail
