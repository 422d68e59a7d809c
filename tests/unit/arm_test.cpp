// The PUMA 560 work cell: DH kinematics from first principles, the ODE plant, and episodes on
// the arm with the rendered camera.
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "camera/rendered_camera.h"
#include "control/controller.h"
#include "episode/episode.h"
#include "plant/puma560_model.h"
#include "plant/puma560_plant.h"
#include "plant/puma560_reference.h"
#include "scene/task.h"
#include "test_camera.h"

namespace vs {
namespace {


JointVector from(const double (&q)[6]) {
  JointVector v;
  for (int i = 0; i < 6; ++i) v[i] = q[i];
  return v;
}

// Standard DH built from Eigen's elementary transforms, independently of link_transform().
Eigen::Isometry3d dh_reference(const JointVector& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    const puma560_ref::Link& L = puma560_ref::kLinks[i];
    T = T * Eigen::AngleAxisd(q[i] + L.offset_rad, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, L.d_m) * Eigen::Translation3d(L.a_m, 0, 0) *
        Eigen::AngleAxisd(L.alpha_rad, Eigen::Vector3d::UnitX());
  }
  return T;
}

JointVector random_q(std::mt19937_64& rng) {
  const JointVector lo = puma560::joint_lower_rad(), hi = puma560::joint_upper_rad();
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lo[i], hi[i])(rng);
  return q;
}

// The camera twist (per iteration) that moves the joints at rates qd (rad/s) through the
// plant's believed hand-eye transform: the inverse of the plant's control path.
Twist twist_for_joint_rates(const Puma560Plant& arm, const JointVector& qd) {
  const puma560::Vector6d V_flange = puma560::jacobian_flange(arm.joints()) * qd;
  const puma560::Vector6d V_cam =
      puma560::adjoint(arm.config().T_flange_cam_believed.inverse()) * V_flange;
  return Twist::from(V_cam * arm.physics_steps_per_frame() * arm.config().physics_dt_s);
}

using test::experiment_camera;  // tests/unit/test_camera.h

// Section 3.5's set-up and halting rules.
EpisodeSetup experiment_setup() {
  EpisodeSetup s;
  s.target = Target{0.0254, 0.60};
  s.halt.converged_on = HaltRules::ErrorNorm::kMax;
  s.halt.converged_px = 1.0;
  s.halt.steady_px = 0.5;
  s.halt.steady_window = 10;
  s.halt.max_iterations = 500;
  return s;
}

// A controller that always commands the same twist (drives the arm somewhere on purpose).
class ConstantTwist final : public Controller {
 public:
  explicit ConstantTwist(const Twist& t) : t_(t) {}
  CommandStatus command(const Observation&, const Goal&, Twist* out) override {
    *out = t_;
    return CommandStatus::kOk;
  }

 private:
  Twist t_;
};

// ---------------------------------------------------------------------------------------------
// Reference data and kinematics

// tests/data/puma560.json: the Robotics Toolbox's PUMA 560 (tests/data/README.md).
TEST(Puma560Reference, MatchesToolboxJson) {
  std::ifstream f(VS_SOURCE_DIR "/tests/data/puma560.json");
  ASSERT_TRUE(f) << VS_SOURCE_DIR "/tests/data/puma560.json is missing";
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j["links"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const auto& l = j["links"][i];
    const puma560_ref::Link& L = puma560_ref::kLinks[i];
    EXPECT_EQ(l["a"].get<double>(), L.a_m);
    EXPECT_EQ(l["d"].get<double>(), L.d_m);
    EXPECT_EQ(l["alpha"].get<double>(), L.alpha_rad);
    EXPECT_EQ(l["offset"].get<double>(), L.offset_rad);
    EXPECT_EQ(l["qlim_rad"][0].get<double>(), L.qlim_rad[0]);
    EXPECT_EQ(l["qlim_rad"][1].get<double>(), L.qlim_rad[1]);
    EXPECT_EQ(l["m"].get<double>(), L.mass_kg);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(l["r"][k].get<double>(), L.com_m[k]);
      EXPECT_EQ(l["I"][k][k].get<double>(), L.inertia[k]);
      for (int c = 0; c < 3; ++c)
        if (c != k) {
          EXPECT_EQ(l["I"][k][c].get<double>(), 0.0);
        }
    }
    EXPECT_EQ(l["Jm"].get<double>(), L.Jm);
    EXPECT_EQ(l["G"].get<double>(), L.G);
    EXPECT_EQ(l["B"].get<double>(), L.B);
    EXPECT_EQ(l["Tc"][0].get<double>(), L.Tc[0]);
    EXPECT_EQ(l["Tc"][1].get<double>(), L.Tc[1]);
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(j["poses_rad"]["qn"][k].get<double>(), puma560_ref::kQn[k]);
    EXPECT_EQ(j["poses_rad"]["qr"][k].get<double>(), puma560_ref::kQr[k]);
    EXPECT_EQ(j["poses_rad"]["qs"][k].get<double>(), puma560_ref::kQs[k]);
  }
}

TEST(Puma560Model, ForwardKinematicsAtNamedPosesByHand) {
  // qz: every joint at zero. Frame 1 is d1 up; the upper arm (a2) runs along +x, the shoulder
  // offset d3 along z1 = -y0, then a3 along x and the forearm d4 straight up (z3 = +z0), and
  // the wrist frames are aligned with the base: T = [I, (a2 + a3, -d3, d1 + d4)].
  const auto& L = puma560_ref::kLinks;
  const Pose Tz = puma560::forward_kinematics(from(puma560_ref::kQz));
  EXPECT_TRUE(Tz.R.isIdentity(1e-15));
  EXPECT_NEAR(Tz.t.x(), L[1].a_m + L[2].a_m, 1e-15);
  EXPECT_NEAR(Tz.t.y(), -L[2].d_m, 1e-15);
  EXPECT_NEAR(Tz.t.z(), L[0].d_m + L[3].d_m, 1e-15);
  // qr (arm straight up): the upper arm vertical, so a2 adds to the height instead.
  const Pose Tr = puma560::forward_kinematics(from(puma560_ref::kQr));
  EXPECT_TRUE(Tr.R.isIdentity(1e-15));
  EXPECT_NEAR(Tr.t.x(), L[2].a_m, 1e-15);
  EXPECT_NEAR(Tr.t.y(), -L[2].d_m, 1e-15);
  EXPECT_NEAR(Tr.t.z(), L[0].d_m + L[1].a_m + L[3].d_m, 1e-15);
  // The default goal (qn with the wrist bent down): the flange z axis points straight down.
  const Pose Tg = puma560::forward_kinematics(Puma560Config::default_goal());
  EXPECT_NEAR(Tg.R.col(2).dot(Eigen::Vector3d(0, 0, -1)), 1.0, 1e-15);
}

TEST(Puma560Model, ForwardKinematicsMatchesElementaryTransforms) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    const JointVector q = random_q(rng);
    const Pose T = puma560::forward_kinematics(q);
    const Eigen::Isometry3d ref = dh_reference(q);
    EXPECT_TRUE(T.R.isApprox(ref.rotation(), 1e-13));
    EXPECT_LT((T.t - ref.translation()).norm(), 1e-13);
  }
}

TEST(Puma560Model, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const JointVector q = random_q(rng);
    const puma560::Matrix6d Jb = puma560::jacobian_base(q);
    const puma560::Matrix6d Jf = puma560::jacobian_flange(q);
    for (int i = 0; i < 6; ++i) {
      JointVector qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Pose Tp = puma560::forward_kinematics(qp), Tm = puma560::forward_kinematics(qm);
      // Spatial (base-frame) velocity: p_dot and w with [w]x = R_dot R^T.
      const Eigen::Vector3d v = (Tp.t - Tm.t) / (2 * h);
      const Eigen::Vector3d w = theta_u(Tp.R * Tm.R.transpose()) / (2 * h);
      EXPECT_LT((Jb.block<3, 1>(0, i) - v).norm(), 1e-8) << "joint " << i;
      EXPECT_LT((Jb.block<3, 1>(3, i) - w).norm(), 1e-8) << "joint " << i;
      // Body twist of the flange, central difference about T(q): T^-1 T(q +- h) =
      // exp(+-h V) + O(h^2) with the h^2 terms equal on both sides, so they cancel.
      const Pose T = puma560::forward_kinematics(q);
      const Pose Dp = T.inverse() * Tp, Dm = T.inverse() * Tm;
      EXPECT_LT((Jf.block<3, 1>(0, i) - (Dp.t - Dm.t) / (2 * h)).norm(), 1e-8) << "joint " << i;
      EXPECT_LT((Jf.block<3, 1>(3, i) - (theta_u(Dp.R) - theta_u(Dm.R)) / (2 * h)).norm(), 1e-8)
          << "joint " << i;
    }
  }
}

TEST(Puma560Model, AdjointMapsCameraTwistToFlangeTwist) {
  // Move the flange by a small body twist; the camera rigidly attached moves by the twist
  // Ad(T_flange_cam)^-1 applied to it: check against composing the poses.
  const Pose Tfc = Puma560Config::default_hand_eye();
  const Twist tc{Eigen::Vector3d(1e-4, -2e-4, 3e-4), Eigen::Vector3d(2e-4, 1e-4, -3e-4)};
  const puma560::Vector6d Vf = puma560::adjoint(Tfc) * tc.stacked();
  const Pose flange_motion = se3_exp(Vf.head<3>(), Vf.tail<3>());
  const Pose cam_motion = Tfc.inverse() * flange_motion * Tfc;
  const Pose expected = se3_exp(tc.v, tc.w);
  EXPECT_LT((cam_motion.t - expected.t).norm(), 1e-12);  // exact: conjugation identity
  EXPECT_TRUE(cam_motion.R.isApprox(expected.R, 1e-12));
}

TEST(Puma560Model, InverseKinematicsRecoversReachablePoses) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.3);
  const JointVector q0 = Puma560Config::default_goal();
  for (int trial = 0; trial < 30; ++trial) {
    JointVector q = q0;
    for (int i = 0; i < 6; ++i) q[i] += n(rng);
    const Pose T = puma560::forward_kinematics(q);
    const puma560::IkResult r = puma560::inverse_kinematics(T, q0);
    ASSERT_TRUE(r.converged) << trial;
    const Pose Tr = puma560::forward_kinematics(r.q_rad);
    EXPECT_LT((Tr.t - T.t).norm(), 1e-9);
    EXPECT_LT(theta_u(Tr.R.transpose() * T.R).norm(), 1e-9);
  }
}

// ---------------------------------------------------------------------------------------------
// The ODE plant

TEST(Puma560Plant, OdeBodiesMatchForwardKinematics) {
  Puma560Plant arm;
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    JointVector q = random_q(rng);
    q = 0.8 * q + 0.2 * (puma560::joint_lower_rad() + puma560::joint_upper_rad()) / 2;
    ASSERT_EQ(arm.set_joints(q), StepStatus::kOk);
    const std::array<Pose, 7> T = puma560::link_frames(q);
    for (int i = 1; i <= 6; ++i) {
      const Pose S = arm.link_pose_sim(i);
      EXPECT_TRUE(S.R.isApprox(T[i].R, 1e-12)) << "link " << i;
      EXPECT_LT((S.t - T[i].t).norm(), 1e-12) << "link " << i;
    }
    // Now let physics run with the motors holding still (gravity on): the bodies must stay on
    // the DH chain of the measured angles, i.e. the hinges turn about the DH axes with the
    // DH sign, and the angles read back are the joint angles.
    JointVector qd;
    qd << 0.2, -0.1, 0.15, 0.3, -0.25, 0.4;  // rad/s: moves every joint
    for (int k = 0; k < 5; ++k) {
      const StepStatus st = arm.apply(twist_for_joint_rates(arm, qd));
      if (st != StepStatus::kOk) break;  // near a limit: the check below still holds
    }
    const std::array<Pose, 7> Tm = puma560::link_frames(arm.joints());
    for (int i = 1; i <= 6; ++i) {
      const Pose S = arm.link_pose_sim(i);
      EXPECT_TRUE(S.R.isApprox(Tm[i].R, 1e-6)) << "link " << i;
      EXPECT_LT((S.t - Tm[i].t).norm(), 1e-6) << "link " << i;
    }
    EXPECT_GT((arm.joints() - q).norm(), 0.05);  // it did move
  }
}

TEST(Puma560Plant, JointRatesTrackTheCommand) {
  Puma560Plant arm;
  ASSERT_EQ(arm.reset(Pose::Identity()), StepStatus::kOk);
  JointVector qd;
  qd << 0.05, -0.04, 0.06, 0.1, -0.08, 0.12;  // rad/s, well inside rate and torque limits
  const JointVector q0 = arm.joints();
  ASSERT_EQ(arm.apply(twist_for_joint_rates(arm, qd)), StepStatus::kOk);
  // The plant's DLS inverts the Jacobian exactly away from singularities.
  EXPECT_LT((arm.last_command() - qd).norm(), 1e-9);
  // The velocity motors hold the commanded rate at the end of the frame ...
  EXPECT_LT((arm.joint_rates() - qd).cwiseAbs().maxCoeff(), 1e-6);
  // ... and the angle moved by the rate times the frame, less the short acceleration at the
  // start of the frame (the torque-limited motors need a few ms against link + motor inertia).
  const double T = arm.physics_steps_per_frame() * arm.config().physics_dt_s;
  const JointVector dq = arm.joints() - q0;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(dq[i], qd[i] * T, 0.03 * std::abs(qd[i] * T)) << i;
}

TEST(Puma560Plant, RateLimitsScaleTheWholeCommand) {
  Puma560Plant arm;
  ASSERT_EQ(arm.reset(Pose::Identity()), StepStatus::kOk);
  JointVector qd;
  qd << 1.0, -0.5, 2.0, 20.0, -4.0, 3.0;  // joint 4 at 4x its 5 rad/s limit
  arm.apply(twist_for_joint_rates(arm, qd));
  const JointVector c = arm.last_command();
  EXPECT_NEAR(c[3], 5.0, 1e-9);                 // the worst joint runs at its limit
  EXPECT_LT((c - qd / 4.0).norm(), 1e-9);       // the direction is kept
}

TEST(Puma560Plant, CameraFollowsACommandedTwist) {
  // From rest the torque-limited motors need a few ms to reach the commanded rates (the wrist:
  // ~0.37 rad/s against G^2 Jm + link inertia ~0.2 kg m^2 at ~21 N m, i.e. ~3.5 ms of a 33 ms
  // frame), so the first frame falls short by ~half that: within 10% of the motion (measured
  // 8.7%). Once moving, what remains is that the plant holds joint rates, not the camera
  // twist, constant over the frame: within 1% (measured 0.2%).
  Puma560Plant arm;
  ASSERT_EQ(arm.reset(Pose::Identity()), StepStatus::kOk);
  const Twist tw{Eigen::Vector3d(0.002, -0.001, 0.003), Eigen::Vector3d(0.01, -0.005, 0.02)};
  for (int k = 0; k < 5; ++k) {
    const Pose T0 = arm.camera();
    ASSERT_EQ(arm.apply(tw), StepStatus::kOk);
    const Pose expected = T0 * se3_exp(tw.v, tw.w);
    const Pose D = expected.inverse() * arm.camera();
    const double err = std::hypot(D.t.norm() / tw.v.norm(), theta_u(D.R).norm() / tw.w.norm());
    EXPECT_LT(err, k == 0 ? 0.10 : 0.01) << "iteration " << k;
  }
}

TEST(Puma560Plant, StopsHoldAJointDrivenIntoThem) {
  // With the joint-limit rule disabled (negative margin) the ODE stop itself must hold.
  Puma560Config cfg;
  cfg.joint_limit_margin_rad = -1.0;
  Puma560Plant arm(cfg);
  JointVector q = Puma560Config::default_goal();
  const double hi = puma560::joint_upper_rad()[4];
  q[4] = hi - 0.05;  // joint 5 just below its upper stop
  ASSERT_EQ(arm.set_joints(q), StepStatus::kOk);
  JointVector qd = JointVector::Zero();
  qd[4] = 1.0;  // rad/s into the stop: 0.033 rad per frame
  for (int k = 0; k < 10; ++k) arm.apply(twist_for_joint_rates(arm, qd));
  EXPECT_LT(arm.joints()[4], hi + 0.01);
  EXPECT_GT(arm.joints()[4], hi - 0.01);
}

TEST(Puma560Plant, ReachingAJointLimitEndsTheFrame) {
  Puma560Plant arm;
  JointVector q = Puma560Config::default_goal();
  const double hi = puma560::joint_upper_rad()[4];
  q[4] = hi - 0.05;
  ASSERT_EQ(arm.set_joints(q), StepStatus::kOk);
  JointVector qd = JointVector::Zero();
  qd[4] = 1.0;
  StepStatus st = StepStatus::kOk;
  int frames = 0;
  while (st == StepStatus::kOk && frames < 10) st = arm.apply(twist_for_joint_rates(arm, qd)), ++frames;
  EXPECT_EQ(st, StepStatus::kJointLimit);
  EXPECT_EQ(frames, 2);  // 0.04 rad to the margin at ~0.033 rad per frame
  EXPECT_NEAR(arm.joints()[4], hi - arm.config().joint_limit_margin_rad, 2e-3);
}

TEST(Puma560Plant, ResetPlacesTheCameraAndRefusesUnreachablePoses) {
  Puma560Plant arm;
  const Target target{0.0254, 0.60};
  // The goal itself.
  ASSERT_EQ(arm.reset(Pose::Identity()), StepStatus::kOk);
  EXPECT_LT((arm.joints() - Puma560Config::default_goal()).norm(), 1e-9);
  EXPECT_LT(arm.camera().t.norm(), 1e-12);
  // A reachable pose is reached exactly (IK and the ODE placement).
  Task rot;
  rot.kind = TaskKind::kOpticalAxisRotation;
  const Pose T30 = initial_camera_pose(rot, 30, target);
  ASSERT_EQ(arm.reset(T30), StepStatus::kOk);
  EXPECT_LT((arm.camera().t - T30.t).norm(), 1e-9);
  EXPECT_LT(theta_u(arm.camera().R.transpose() * T30.R).norm(), 1e-9);
  // Outside the workspace (3 m away): no IK solution.
  Pose far;
  far.t = Eigen::Vector3d(0, 0, -3.0);
  EXPECT_EQ(arm.reset(far), StepStatus::kUnreachable);
  // The defaults reproduce the paper's reach (sections 4.9 and 4.11): 120 deg about the
  // optical axis is attainable and 130 is not (wrist joint 6); 40 deg of feature rotation is
  // attainable and 45 is not (joint 5).
  EXPECT_EQ(arm.reset(initial_camera_pose(rot, 120, target)), StepStatus::kOk);
  EXPECT_EQ(arm.reset(initial_camera_pose(rot, 125, target)), StepStatus::kOk);
  EXPECT_EQ(arm.reset(initial_camera_pose(rot, 130, target)), StepStatus::kUnreachable);
  Task feat;
  feat.kind = TaskKind::kFeatureRotation;
  EXPECT_EQ(arm.reset(initial_camera_pose(feat, 40, target)), StepStatus::kOk);
  EXPECT_EQ(arm.reset(initial_camera_pose(feat, 45, target)), StepStatus::kUnreachable);
  // The optical-axis translations of section 4.10 are all reachable.
  Task tr;
  tr.kind = TaskKind::kOpticalAxisTranslation;
  for (double m : {-0.10, 0.10}) EXPECT_EQ(arm.reset(initial_camera_pose(tr, m, target)), StepStatus::kOk);
}

// ---------------------------------------------------------------------------------------------
// Episodes on the arm

Episode arm_episode(const Pose& T0) {
  Episode ep;
  ep.controller = "ibvs";
  ep.seed = 11;
  ep.T_goal_cam_initial = T0;
  return ep;
}

TEST(Puma560Plant, IbvsConvergesOnTheArm) {
  const EpisodeSetup setup = experiment_setup();
  Puma560Plant arm;
  RenderedCamera cam(experiment_camera());
  ControllerOptions opts;
  opts.intrinsics = experiment_camera();
  opts.gains = Gains::Constant(0.15);
  auto ibvs = make_controller("ibvs", opts);
  ASSERT_TRUE(ibvs);
  Task task;
  task.kind = TaskKind::kOpticalAxisRotation;
  Pose T0 = initial_camera_pose(task, 30, setup.target);
  T0.t += Eigen::Vector3d(0.02, -0.01, -0.03);  // and off the goal by a few cm
  const EpisodeResult r = run_episode(arm_episode(T0), setup, *ibvs, arm, cam, nullptr);
  EXPECT_TRUE(is_success(r.outcome)) << outcome_name(r.outcome);
  EXPECT_LT(r.final_error_px, 1.0);
  EXPECT_LT(r.iterations, 200);
  EXPECT_LT(arm.camera().t.norm(), 0.002);  // back at the goal to ~mm (1 px ~ 0.5 mm here)
  RecordProperty("iterations", r.iterations);
}

TEST(Puma560Plant, EpisodeOutcomesFromThePhysics) {
  const EpisodeSetup setup = experiment_setup();
  Puma560Plant arm;
  RenderedCamera cam(experiment_camera());
  Task rot;
  rot.kind = TaskKind::kOpticalAxisRotation;
  const Pose off_goal = initial_camera_pose(rot, 10, setup.target);
  // Rolling about the optical axis forever drives the wrist (joint 6) into its limit.
  {
    ConstantTwist roll(Twist{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.1)});
    // (Start 10 deg off the goal: at the goal itself the episode would converge at once.)
    const EpisodeResult r = run_episode(arm_episode(off_goal), setup, roll, arm, cam, nullptr);
    EXPECT_EQ(r.outcome, Outcome::kJointLimit);
    EXPECT_NEAR(arm.joints()[5], puma560::joint_upper_rad()[5] - arm.config().joint_limit_margin_rad, 0.01);
  }
  // Sliding sideways pushes the dots out of the 640x480 image.
  {
    ConstantTwist slide(Twist{Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d::Zero()});
    const EpisodeResult r = run_episode(arm_episode(off_goal), setup, slide, arm, cam, nullptr);
    EXPECT_EQ(r.outcome, Outcome::kFeatureLost);
    // Lost when the dots' rims reach the edge: (319.5 - 50.8 - 8 px) * 0.6 m / 1200 px = 13 cm.
    EXPECT_NEAR(std::abs(arm.camera().t.x()), 0.13, 0.011);
  }
  // 45 deg of feature rotation cannot be reached (section 4.11).
  {
    Task feat;
    feat.kind = TaskKind::kFeatureRotation;
    ConstantTwist idle(Twist{});
    const EpisodeResult r = run_episode(arm_episode(initial_camera_pose(feat, 45, setup.target)),
                                        setup, idle, arm, cam, nullptr);
    EXPECT_EQ(r.outcome, Outcome::kUnreachable);
  }
}

TEST(Puma560Plant, PlantsInParallelThreadsAgreeWithSequential) {
  auto run = [](double deg) {
    const EpisodeSetup setup = experiment_setup();
    Puma560Plant arm;
    RenderedCamera cam(experiment_camera());
    ControllerOptions opts;
    opts.intrinsics = experiment_camera();
    opts.gains = Gains::Constant(0.15);
    auto ibvs = make_controller("ibvs", opts);
    Task task;
    task.kind = TaskKind::kOpticalAxisRotation;
    const EpisodeResult r = run_episode(arm_episode(initial_camera_pose(task, deg, setup.target)),
                                        setup, *ibvs, arm, cam, nullptr);
    return std::make_pair(r.iterations, arm.joints());
  };
  const auto a = run(20), b = run(40);
  std::pair<int, JointVector> pa, pb;
  std::thread ta([&] { pa = run(20); }), tb([&] { pb = run(40); });
  ta.join();
  tb.join();
  EXPECT_EQ(pa.first, a.first);
  EXPECT_EQ(pb.first, b.first);
  EXPECT_EQ(pa.second, a.second);  // bit-identical: each plant owns its world
  EXPECT_EQ(pb.second, b.second);
}

}  // namespace
}  // namespace vs
