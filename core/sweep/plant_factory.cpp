#include "sweep/plant_factory.h"

#include <cmath>

#include "geometry/angles.h"
#include "plant/kinematic_plant.h"
#include "spec/spec_yaml.h"
#include "sweep/sweep.h"

namespace vs {

namespace {

bool is_arm(const spec::Spec& s) { return s.servo().plant.is_puma560(); }

// The work cell's settings of a spec (its defaults on another plant).
const spec::Puma560PlantSpec& arm_of(const spec::Spec& s) {
  static const spec::Puma560PlantSpec defaults;
  return is_arm(s) ? *s.servo().plant.puma560() : defaults;
}

}  // namespace

Pose pose_of(const spec::RigidSpec& r) { return Puma560Config::pose_of(r.translation_m, r.theta_u_deg); }

Puma560Config puma560_config_of(const spec::Spec& s) {
  const spec::Puma560PlantSpec& p = arm_of(s);
  Puma560Config c = p.arm;
  for (int i = 0; i < 6; ++i) c.q_goal_rad[i] = rad_from_deg(p.goal_joints_deg[i]);
  c.T_flange_cam = pose_of(p.hand_eye);
  c.T_flange_cam_believed = c.T_flange_cam * pose_of(s.servo().plant.calibration_error.hand_eye);
  return c;
}

RenderConfig render_config_of(const spec::Spec& s) { return arm_of(s).camera; }

NoiseModel noise_model_of(const spec::Spec& s, double sigma_px) {
  NoiseModel m;
  m.kind = s.noise.kind == "uniform_quantization"     ? NoiseKind::kUniformQuantization
           : s.noise.kind == "gaussian_with_outliers" ? NoiseKind::kGaussianWithOutliers
                                                      : NoiseKind::kGaussian;
  m.sigma_px = sigma_px;
  m.quantization_px = s.noise.quantization_px;
  m.outlier_probability = s.noise.outlier_probability;
  m.outlier_px = s.noise.outlier_px;
  return m;
}

Intrinsics believed_intrinsics_of(const spec::Spec& s) {
  Intrinsics K = spec::intrinsics_of(s.camera);
  const spec::CalibrationErrorSpec& e = s.servo().plant.calibration_error;
  K.focal_px *= e.focal_scale;
  K.u0_px += e.principal_point_px[0];
  K.v0_px += e.principal_point_px[1];
  return K;
}

std::function<std::unique_ptr<Plant>()> plant_factory(const spec::Spec& s) {
  if (!is_arm(s)) return [] { return std::make_unique<KinematicPlant>(); };
  const Puma560Config c = puma560_config_of(s);
  return [c] { return std::make_unique<Puma560Plant>(c); };
}

std::function<std::unique_ptr<FeatureSensor>(double)> sensor_factory(const spec::Spec& s) {
  const Lens lens = spec::lens_of(s.camera);
  if (!is_arm(s)) {
    const NoiseModel model = noise_model_of(s, 0.0);
    return [lens, model](double sigma) {
      NoiseModel m = model;
      m.sigma_px = sigma;
      return std::make_unique<IdealCamera>(lens, m);
    };
  }
  const RenderConfig r = render_config_of(s);
  // The spec refuses sigma_px != 0 on the arm (its noise is the image's, per pixel).
  return [lens, r](double) { return std::make_unique<RenderedCamera>(lens, r); };
}

void configure_plant(const spec::Spec& s, SweepSetup* setup) {
  setup->make_plant = plant_factory(s);
  setup->make_sensor = sensor_factory(s);
  const Intrinsics believed = believed_intrinsics_of(s);
  for (auto& [name, c] : setup->controllers) c.options.intrinsics = believed;
}

}  // namespace vs
