// From a spec to the pieces an episode runs on: the plant, the sensor, and the intrinsics the
// controllers believe. For `plant.kind: kinematic` these are the exponential-map camera and the
// ideal camera; for `puma560` the work cell of section 3.5 (docs/ARM.md): the ODE arm and the
// rendered camera. Both see through the spec's lens (camera.distortion, camera.undistort), and
// on both the controllers believe the intrinsics off by plant.calibration_error.
//
// Units: the spec's degrees become radians here (goal joints, hand-eye rotations); metres,
// seconds and pixels pass through. Frames: the hand-eye transforms are T_flange_cam (camera in
// the flange frame); the believed one is T_flange_cam * E with E = calibration_error.hand_eye
// (the believed camera frame in the true camera frame).
#pragma once

#include <functional>
#include <memory>

#include "camera/pinhole.h"
#include "camera/rendered_camera.h"
#include "camera/sensor.h"
#include "plant/plant.h"
#include "plant/puma560_plant.h"
#include "spec/spec.h"

namespace vs {

struct SweepSetup;

// A spec's rigid transform {translation_m, theta_u_deg} as a Pose (degrees to radians).
Pose pose_of(const spec::RigidSpec& r);
// The arm's configuration from spec.plant (true and believed hand-eye, goal joints, limits;
// Puma560Config's defaults for a spec of the kinematic plant).
Puma560Config puma560_config_of(const spec::Spec& s);
// The rendered camera's settings from spec.plant (dot radius, sensor noise; RenderConfig's
// defaults for a spec of the kinematic plant).
RenderConfig render_config_of(const spec::Spec& s);
// The pixel noise of spec.noise at standard deviation sigma_px.
NoiseModel noise_model_of(const spec::Spec& s, double sigma_px);
// The true intrinsics are the camera section's; the controllers believe these, on every plant:
// focal length scaled by calibration_error.focal_scale, principal point offset by
// calibration_error.principal_point_px (identical to the truth by default).
Intrinsics believed_intrinsics_of(const spec::Spec& s);

// One plant per call (the sweep calls it once per worker thread), one sensor per call (per
// thread and sigma). The sensor's lens is the true one.
std::function<std::unique_ptr<Plant>()> plant_factory(const spec::Spec& s);
std::function<std::unique_ptr<FeatureSensor>(double sigma_px)> sensor_factory(const spec::Spec& s);

// make_plan's hook: sets setup->make_plant and make_sensor (the kinematic plant and ideal
// camera, or the work cell), and every controller's believed intrinsics.
void configure_plant(const spec::Spec& s, SweepSetup* setup);

}  // namespace vs
