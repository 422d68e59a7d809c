#include "plant/puma560_plant.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include <Eigen/SVD>
#include <ode/ode.h>

#include "plant/puma560_reference.h"

static_assert(sizeof(dReal) == 8, "vsbench needs ODE built in double precision");

namespace vs {

namespace {

// ODE is initialised once per process; every thread that touches ODE needs its own data
// (STACK.md), released when the thread ends.
struct OdeThreadData {
  OdeThreadData() { dAllocateODEDataForThread(dAllocateMaskAll); }
  ~OdeThreadData() { dCleanupODEAllDataForThread(); }
};

void ensure_ode() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local OdeThreadData data;
  (void)data;
}

double wrap_pi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

struct Puma560Plant::Ode {
  dWorldID world = nullptr;
  // Each world steps on its own (self-threaded, i.e. in the caller's thread) threading
  // implementation. Without one, ODE 0.16 steps every world on one process-wide default
  // implementation whose job list is not thread-safe: two plants stepping in two threads then
  // abort in ReleaseAJob() ("m_dependencies_count != 0"), as the sweep's workers did.
  dThreadingImplementationID threading = nullptr;
  std::array<dBodyID, 6> body{};
  std::array<dJointID, 6> hinge{};
  std::array<Eigen::Vector3d, 6> com;  // centre of mass in the link frame (body origin)
  ~Ode() {
    if (world) {
      dWorldSetStepThreadingImplementation(world, nullptr, nullptr);
      dWorldDestroy(world);  // destroys the bodies and joints too
    }
    if (threading) dThreadingFreeImplementation(threading);
  }
};

Puma560Plant::Puma560Plant(const Puma560Config& cfg) : cfg_(cfg), ode_(std::make_unique<Ode>()) {
  ensure_ode();
  lower_ = puma560::joint_lower_rad();
  upper_ = puma560::joint_upper_rad();
  steps_per_frame_ = std::max(1, static_cast<int>(std::lround(cfg_.frame_period_s / cfg_.physics_dt_s)));

  T_base_goal_ = puma560::forward_kinematics(cfg_.q_goal_rad) * cfg_.T_flange_cam;
  T_goal_base_ = T_base_goal_.inverse();
  Ad_believed_ = puma560::adjoint(cfg_.T_flange_cam_believed);

  Ode& o = *ode_;
  o.world = dWorldCreate();
  o.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(o.world, dThreadingImplementationGetFunctions(o.threading),
                                       o.threading);
  const double g = cfg_.gravity ? 1.0 : 0.0;
  dWorldSetGravity(o.world, g * puma560_ref::kGravity[0], g * puma560_ref::kGravity[1],
                   g * puma560_ref::kGravity[2]);
  for (int i = 0; i < 6; ++i) {
    const puma560_ref::Link& L = puma560_ref::kLinks[i];
    o.com[i] = Eigen::Vector3d(L.com_m[0], L.com_m[1], L.com_m[2]);
    // Inertia about the COM in link-frame axes (= body axes; ODE wants the COM at the body
    // origin). The reflected motor inertia G^2 Jm spins about the joint axis z_{i-1}, which in
    // frame i is Rx(-alpha) e_z = (0, sin alpha, cos alpha): adding it to the link is the usual
    // approximation (exact for the motor's own axis, ignores its gyroscopic coupling).
    Eigen::Matrix3d I = Eigen::Vector3d(L.inertia[0], L.inertia[1], L.inertia[2]).asDiagonal();
    double m = L.mass_kg;
    if (i == 0) {
      // The toolbox gives link 1 no mass and only Iyy (its joint axis). ODE needs a positive
      // mass and a positive-definite inertia: 1 kg on the joint axis (no gravity torque, only
      // loads the fixed base) and Ixx = Izz = Iyy, which the hinge to the world makes inert.
      m = 1.0;
      I(0, 0) = I(2, 2) = I(1, 1);
    }
    if (cfg_.motor_inertia) {
      const Eigen::Vector3d a(0.0, std::sin(L.alpha_rad), std::cos(L.alpha_rad));
      I += L.G * L.G * L.Jm * a * a.transpose();
    }
    dMass mass;
    dMassSetParameters(&mass, m, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    o.body[i] = dBodyCreate(o.world);
    dBodySetMass(o.body[i], &mass);
    o.hinge[i] = dJointCreateHinge(o.world, nullptr);
    // Body 1 turns relative to the fixed world (the base), body i relative to body i-1; the
    // hinge angle is then body i's rotation about z_{i-1}, i.e. +q_i.
    dJointAttach(o.hinge[i], o.body[i], i == 0 ? nullptr : o.body[i - 1]);
    dJointSetHingeParam(o.hinge[i], dParamFMax, cfg_.torque_limit_nm[i]);
  }
  // Attach the hinges once, at the middle of every joint's range: ODE measures a hinge angle
  // from the configuration at which its anchor and axis were set, wrapped to [-pi, pi]
  // (STACK.md), so q_i = q_attach_i + hinge angle (unwrapped), and a stop at lower/upper is
  // representable exactly when the half-range is below pi: joints 1-5 (ranges of 200-320
  // deg). Joint 6 turns through 532 deg: it has no ODE stop, only the joint-limit rule on the
  // unwrapped angle in apply(). The hinge's anchor and axis are fixed in both bodies' frames,
  // so later placements (place(), which only moves the bodies) keep the chain consistent.
  q_attach_ = (lower_ + upper_) / 2;
  set_body_poses(q_attach_);
  const std::array<Pose, 7> T = puma560::link_frames(q_attach_);
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d p = T[i].t, z = T[i].R.col(2);
    dJointSetHingeAnchor(o.hinge[i], p.x(), p.y(), p.z());
    dJointSetHingeAxis(o.hinge[i], z.x(), z.y(), z.z());
    const double lo = lower_[i] - q_attach_[i], hi = upper_[i] - q_attach_[i];
    if (lo > -M_PI && hi < M_PI) {
      dJointSetHingeParam(o.hinge[i], dParamLoStop, lo);
      dJointSetHingeParam(o.hinge[i], dParamHiStop, hi);
    }
  }
  place(cfg_.q_goal_rad);
}

Puma560Plant::~Puma560Plant() { ensure_ode(); }

void Puma560Plant::set_body_poses(const JointVector& q) {
  Ode& o = *ode_;
  const std::array<Pose, 7> T = puma560::link_frames(q);
  for (int i = 0; i < 6; ++i) {
    const Pose& Ti = T[i + 1];
    const Eigen::Vector3d p = Ti * o.com[i];
    dMatrix3 R;  // row-major 3x4
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[4 * r + c] = Ti.R(r, c);
      R[4 * r + 3] = 0;
    }
    dBodySetPosition(o.body[i], p.x(), p.y(), p.z());
    dBodySetRotation(o.body[i], R);
    dBodySetLinearVel(o.body[i], 0, 0, 0);
    dBodySetAngularVel(o.body[i], 0, 0, 0);
  }
}

void Puma560Plant::place(const JointVector& q) {
  set_body_poses(q);
  for (int i = 0; i < 6; ++i) dJointSetHingeParam(ode_->hinge[i], dParamVel, 0);
  q_ = q;
  qd_cmd_.setZero();
}

void Puma560Plant::read_joints() {
  for (int i = 0; i < 6; ++i) {
    const double a = q_attach_[i] + dJointGetHingeAngle(ode_->hinge[i]);
    q_[i] += wrap_pi(a - q_[i]);  // unwrap: a joint turns far less than pi per step
  }
}

StepStatus Puma560Plant::set_joints(const JointVector& q) {
  ensure_ode();
  const double m = cfg_.joint_limit_margin_rad;
  if (!q.allFinite() || ((q - lower_).array() <= m).any() || ((upper_ - q).array() <= m).any())
    return StepStatus::kUnreachable;
  place(q);
  return StepStatus::kOk;
}

StepStatus Puma560Plant::reset(const Pose& T_goal_cam) {
  ensure_ode();
  const Pose T_base_flange = T_base_goal_ * T_goal_cam * cfg_.T_flange_cam.inverse();
  const puma560::IkResult ik = puma560::inverse_kinematics(T_base_flange, cfg_.q_goal_rad);
  if (!ik.converged || set_joints(ik.q_rad) != StepStatus::kOk) {
    place(cfg_.q_goal_rad);
    return StepStatus::kUnreachable;
  }
  return StepStatus::kOk;
}

Pose Puma560Plant::link_pose_sim(int i) const {
  const dBodyID b = ode_->body[i - 1];
  const dReal* p = dBodyGetPosition(b);
  const dReal* R = dBodyGetRotation(b);
  Pose T;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.R(r, c) = R[4 * r + c];
  T.t = Eigen::Vector3d(p[0], p[1], p[2]) - T.R * ode_->com[i - 1];
  return T;
}

Pose Puma560Plant::camera() const { return T_goal_base_ * link_pose_sim(6) * cfg_.T_flange_cam; }

JointVector Puma560Plant::joint_rates() const {
  JointVector qd;
  for (int i = 0; i < 6; ++i) qd[i] = dJointGetHingeAngleRate(ode_->hinge[i]);
  return qd;
}

StepStatus Puma560Plant::apply(const Twist& twist) {
  ensure_ode();
  Ode& o = *ode_;
  // The twist is the motion of one iteration; the frame is simulated as whole physics steps,
  // so divide by their total duration to move by exactly the commanded amount.
  const double T_frame = steps_per_frame_ * cfg_.physics_dt_s;
  const puma560::Vector6d V_cam = twist.stacked() / T_frame;     // m/s, rad/s, camera frame
  const puma560::Vector6d V_flange = Ad_believed_ * V_cam;       // flange frame

  // Damped least squares on the flange Jacobian at the measured angles.
  const puma560::Matrix6d J = puma560::jacobian_flange(q_);
  const Eigen::JacobiSVD<puma560::Matrix6d> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const puma560::Vector6d s = svd.singularValues();
  const double eps = cfg_.dls_sigma_threshold, smin = s[5];
  const double lambda2 = smin < eps ? (1.0 - (smin / eps) * (smin / eps)) *
                                          cfg_.dls_lambda_max * cfg_.dls_lambda_max
                                    : 0.0;
  const puma560::Vector6d gain = s.array() / (s.array().square() + lambda2);
  JointVector qd = svd.matrixV() * gain.asDiagonal() * (svd.matrixU().transpose() * V_flange);
  if (!qd.allFinite()) return StepStatus::kNumerical;

  // Rate limits: scale the whole vector so the joint closest to its limit runs at it; this
  // keeps the direction of the flange motion (clamping joints one by one would not).
  double over = 1.0;
  for (int i = 0; i < 6; ++i) over = std::max(over, std::abs(qd[i]) / cfg_.rate_limit_rad_s[i]);
  qd /= over;
  qd_cmd_ = qd;
  for (int i = 0; i < 6; ++i) dJointSetHingeParam(o.hinge[i], dParamVel, qd[i]);

  const double m = cfg_.joint_limit_margin_rad;
  for (int n = 0; n < steps_per_frame_; ++n) {
    if (n % 64 == 0 && cancelled()) return StepStatus::kOk;  // 64 steps: well under 1 ms
    if (cfg_.friction) {
      for (int i = 0; i < 6; ++i) {
        // Motor-side friction tau_m = -(B w_m + Tc(sign w_m)) at w_m = G q_dot, referred to
        // the joint as G tau_m (the velocity motor has to overcome it within its torque limit).
        const puma560_ref::Link& L = puma560_ref::kLinks[i];
        const double wm = L.G * dJointGetHingeAngleRate(o.hinge[i]);
        const double tc = wm > 1e-6 ? L.Tc[0] : wm < -1e-6 ? L.Tc[1] : 0.0;
        dJointAddHingeTorque(o.hinge[i], L.G * -(L.B * wm + tc));
      }
    }
    dWorldStep(o.world, cfg_.physics_dt_s);
    read_joints();
    if (!q_.allFinite()) return StepStatus::kNumerical;
    if (((q_ - lower_).array() <= m).any() || ((upper_ - q_).array() <= m).any()) {
      for (int i = 0; i < 6; ++i) dJointSetHingeParam(o.hinge[i], dParamVel, 0);
      return StepStatus::kJointLimit;
    }
  }
  return StepStatus::kOk;
}

}  // namespace vs
