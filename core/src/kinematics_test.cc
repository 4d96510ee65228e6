#include "dexwrench/kinematics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>

#include "dexwrench/error.h"
#include "dexwrench/random.h"
#include "test_hand.h"
#include "test_util.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;

// Random poses: root anywhere near the origin, any rotation, joints strictly inside the limits.
std::vector<double> random_q(const HandModel& hand, int batch, std::uint64_t seed,
                             double margin = 0.01) {
  Rng rng(seed);
  std::vector<double> q(static_cast<std::size_t>(batch) * hand.q_size());
  for (int b = 0; b < batch; ++b) {
    double* p = q.data() + b * hand.q_size();
    for (int i = 0; i < 3; ++i) p[i] = 0.2 * (rng.uniform() - 0.5);
    for (int i = 3; i < 7; ++i) p[i] = rng.normal();  // any norm: FK normalizes
    for (int j = 0; j < hand.dof_count(); ++j) {
      const double lo = hand.dofs[j].lower, hi = hand.dofs[j].upper;
      const double m = std::min(margin, (hi - lo) / 4);
      p[7 + j] = lo + m + (hi - lo - 2 * m) * rng.uniform();
    }
  }
  return q;
}

std::vector<double> random_vector(std::size_t size, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> v(size);
  for (double& x : v) x = rng.normal();
  return v;
}

// The independent reference: Eigen transforms composed joint by joint from the model's data.
std::vector<Eigen::Isometry3d> eigen_chain(const HandModel& hand, const double* q) {
  std::vector<Eigen::Isometry3d> poses(hand.links.size());
  poses[0] = Eigen::Isometry3d::Identity();
  poses[0].linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  poses[0].translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  for (const HandJoint& joint : hand.joints) {
    double value = joint.offset;
    for (const JointTerm& term : joint.terms) value += term.coefficient * q[7 + term.dof];
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    origin.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
        joint.origin.rotation.data());
    origin.translation() = Eigen::Vector3d(joint.origin.translation.data());
    const Eigen::Vector3d axis(joint.axis.data());
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::kRevolute)
      motion.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
    if (joint.type == JointType::kPrismatic) motion.translation() = value * axis;
    poses[joint.child_link] = poses[joint.parent_link] * origin * motion;
  }
  return poses;
}

// E = <w_s, spheres(q ⊕ δ)> + <w_c, contacts(q ⊕ δ)> as a function of δ, for check_gradient.
testing::GradientFunction energy_of(const Kinematics& kin, const std::vector<double>& q,
                                    const std::vector<int>& fingers, const std::vector<double>& w_s,
                                    const std::vector<double>& w_c) {
  return [&kin, q, fingers, w_s, w_c](const std::vector<double>& delta, std::vector<double>* grad) {
    std::vector<double> moved(q.size());
    kin.retract(q.data(), delta.data(), 1, moved.data());
    KinematicsState state;
    kin.forward(moved.data(), 1, fingers, state);
    double e = 0;
    for (std::size_t i = 0; i < w_s.size(); ++i) e += w_s[i] * state.spheres[i];
    for (std::size_t i = 0; i < w_c.size(); ++i) e += w_c[i] * state.contacts[i];
    if (grad) {
      grad->assign(kin.tangent_size(), 0.0);
      kin.backward(state, w_s.data(), w_c.data(), grad->data());
    }
    return e;
  };
}

TEST(Kinematics, ForwardMatchesComposedEigenTransforms) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  const int batch = 5;
  const std::vector<double> q = random_q(hand, batch, 1);
  KinematicsState state;
  kin.forward(q.data(), batch, {0, 1}, state);
  for (int b = 0; b < batch; ++b) {
    const auto poses = eigen_chain(hand, q.data() + b * hand.q_size());
    for (std::size_t l = 0; l < hand.links.size(); ++l) {
      const double* pose = state.link_poses.data() + (b * hand.links.size() + l) * 12;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(pose[3 * i + j], poses[l].linear()(i, j), 1e-12);
        EXPECT_NEAR(pose[9 + i], poses[l].translation()(i), 1e-12);
      }
    }
    for (std::size_t s = 0; s < hand.spheres.size(); ++s) {
      const Eigen::Vector3d x =
          poses[hand.spheres[s].link] * Eigen::Vector3d(hand.spheres[s].center.data());
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(state.spheres[(b * hand.spheres.size() + s) * 3 + i], x(i), 1e-12);
    }
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3d x =
          poses[hand.fingers[f].link] * Eigen::Vector3d(hand.fingers[f].center.data());
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(state.contacts[(b * 2 + f) * 3 + i], x(i), 1e-12);
    }
  }
}

TEST(Kinematics, CoupledJointsSeeTheirRule) {
  // Joints b and c both see (q_b + q_c) / 2: (0.2, 0.6) and (0.4, 0.4) give the same hand.
  const Kinematics kin(testing::make_test_hand());
  std::vector<double> q1 = seed_pose(kin.model()), q2 = q1;
  q1[9] = 0.2, q1[10] = 0.6;
  q2[9] = 0.4, q2[10] = 0.4;
  KinematicsState s1, s2;
  kin.forward(q1.data(), 1, {1}, s1);
  kin.forward(q2.data(), 1, {1}, s2);
  for (std::size_t i = 0; i < s1.link_poses.size(); ++i)
    EXPECT_NEAR(s1.link_poses[i], s2.link_poses[i], 1e-15);
  // ... and the gradient splits evenly between the two q entries.
  std::vector<double> grad(kin.tangent_size());
  const double adjoint[3] = {0.3, -1.0, 0.5};
  kin.backward(s1, nullptr, adjoint, grad.data());
  EXPECT_NEAR(grad[8], grad[9], 1e-15);
  EXPECT_GT(std::abs(grad[8]), 1e-4);
}

TEST(Kinematics, BackwardMatchesFiniteDifferences) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    SCOPED_TRACE(seed);
    const std::vector<double> q = random_q(hand, 1, seed);
    const auto check = testing::check_gradient(
        energy_of(kin, q, {1, 0}, random_vector(hand.spheres.size() * 3, 10 + seed),
                  random_vector(6, 20 + seed)),
        std::vector<double>(kin.tangent_size(), 0.0), 1e-6);
    EXPECT_LT(check.max_abs_error, 1e-8) << "worst tangent component " << check.worst;
  }
}

TEST(Kinematics, NullAdjointsCountAsZero) {
  const Kinematics kin(testing::make_test_hand());
  const std::vector<double> q = random_q(kin.model(), 3, 4);
  KinematicsState state;
  kin.forward(q.data(), 3, {0}, state);
  std::vector<double> grad(3 * kin.tangent_size(), 7.0);
  kin.backward(state, nullptr, nullptr, grad.data());
  for (double g : grad) EXPECT_EQ(g, 0.0);
}

TEST(Kinematics, PointJacobianMatchesFiniteDifferencesAndBackward) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  const int T = kin.tangent_size();
  const std::vector<double> q = random_q(hand, 1, 7);
  for (std::size_t s = 0; s < hand.spheres.size(); ++s) {
    SCOPED_TRACE(s);
    std::vector<double> jacobian(3 * T);
    kin.point_jacobian(q.data(), hand.spheres[s].link, hand.spheres[s].center.data(),
                       jacobian.data());
    // Each row against central differences of the sphere centre.
    for (int row = 0; row < 3; ++row) {
      std::vector<double> w(hand.spheres.size() * 3, 0.0);
      w[3 * s + row] = 1;
      const auto check =
          testing::check_gradient(energy_of(kin, q, {}, w, {}), std::vector<double>(T, 0.0));
      for (int t = 0; t < T; ++t) {
        EXPECT_NEAR(jacobian[row * T + t], check.numeric[t], 1e-8)
            << "row " << row << " column " << t;
        EXPECT_NEAR(jacobian[row * T + t], check.analytic[t], 1e-12)
            << "row " << row << " column " << t;
      }
    }
  }
}

TEST(Kinematics, RetractIsABodyFramePerturbationThatKeepsTheQuaternionUnit) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  std::vector<double> q = random_q(hand, 1, 3);
  q[7] = 0;  // room for the joint step below
  const Eigen::Quaterniond before = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  std::vector<double> delta = {0.01, -0.02, 0.03, 0.3, -0.2, 0.5, 0.1, 0.0, 0.0, 0.0};
  std::vector<double> out(q.size());
  kin.retract(q.data(), delta.data(), 1, out.data());
  // R(q ⊕ δ) = R(q) exp(δ_rot); translation adds.
  const Eigen::Quaterniond after(out[3], out[4], out[5], out[6]);
  EXPECT_NEAR(after.norm(), 1.0, 1e-15);
  const Eigen::Vector3d v(0.3, -0.2, 0.5);
  const Eigen::Matrix3d expected =
      before.toRotationMatrix() * Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  EXPECT_LT((after.toRotationMatrix() - expected).norm(), 1e-14);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out[i], q[i] + delta[i]);
  EXPECT_DOUBLE_EQ(out[7], q[7] + 0.1);
  // In place, and a tiny rotation takes the series branch.
  delta = {0, 0, 0, 1e-10, 0, 0, 0, 0, 0, 0};
  kin.retract(out.data(), delta.data(), 1, out.data());
  EXPECT_NEAR(Eigen::Quaterniond(out[3], out[4], out[5], out[6]).angularDistance(after), 1e-10,
              1e-15);
}

TEST(Kinematics, RetractAndClampKeepJointsInsideTheLimits) {
  const Kinematics kin(testing::make_test_hand());
  std::vector<double> q = seed_pose(kin.model());
  const std::vector<double> delta = {0, 0, 0, 0, 0, 0, 5.0, -1.0, 0.1, -3.0};
  kin.retract(q.data(), delta.data(), 1, q.data());
  EXPECT_EQ(q[7], 1.0);  // a: upper
  EXPECT_EQ(q[8], 0.0);  // slide: lower
  EXPECT_NEAR(q[9], 0.3, 1e-15);
  EXPECT_EQ(q[10], 0.0);  // c: lower
  q[7] = -4;
  kin.clamp_joints(q.data(), 1);
  EXPECT_EQ(q[7], -1.0);
}

TEST(Kinematics, JointLimitViolationIsL1WithItsGradient) {
  const Kinematics kin(testing::make_test_hand());
  std::vector<double> q = seed_pose(kin.model());
  std::vector<double> q2 = q;
  q2[7] = 1.25;  // 0.25 above
  q2[8] = -0.5;  // 0.5 below
  q.insert(q.end(), q2.begin(), q2.end());
  double violation[2];
  std::vector<double> grad(2 * kin.tangent_size());
  kin.joint_limit_violation(q.data(), 2, violation, grad.data());
  EXPECT_EQ(violation[0], 0.0);
  EXPECT_NEAR(violation[1], 0.75, 1e-15);
  const std::vector<double> expected = {0, 0, 0, 0, 0, 0, 1, -1, 0, 0};
  EXPECT_EQ(std::vector<double>(grad.begin() + kin.tangent_size(), grad.end()), expected);
  kin.joint_limit_violation(q.data(), 2, violation, nullptr);
  EXPECT_NEAR(violation[1], 0.75, 1e-15);
}

TEST(Kinematics, ResultsDoNotDependOnBatchPositionOrThreads) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  const int batch = 40, T = kin.tangent_size(), S = kin.sphere_count();
  const std::vector<double> q = random_q(hand, batch, 11);
  const std::vector<double> ds = random_vector(batch * S * 3, 12),
                            dc = random_vector(batch * 2 * 3, 13);
  auto run = [&](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    KinematicsState state;
    std::vector<double> grad(batch * T);
    kin.forward(q.data(), batch, {0, 1}, state);
    kin.backward(state, ds.data(), dc.data(), grad.data());
    omp_set_num_threads(saved);
    std::vector<double> all = state.spheres;
    all.insert(all.end(), state.contacts.begin(), state.contacts.end());
    all.insert(all.end(), grad.begin(), grad.end());
    return all;
  };
  const std::vector<double> one = run(1);
  EXPECT_EQ(run(2), one);
  EXPECT_EQ(run(3), one);
  // Pose 17 alone gives bit for bit the same gradient.
  KinematicsState state;
  std::vector<double> grad(T);
  kin.forward(q.data() + 17 * hand.q_size(), 1, {0, 1}, state);
  kin.backward(state, ds.data() + 17 * S * 3, dc.data() + 17 * 6, grad.data());
  const std::size_t offset = batch * S * 3 + batch * 6 + 17 * T;
  EXPECT_EQ(grad, std::vector<double>(one.begin() + offset, one.begin() + offset + T));
}

TEST(Kinematics, RootPoseForPalmPutsThePalmFrameThere) {
  const Kinematics kin(testing::make_test_hand());
  const HandModel& hand = kin.model();
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> palm_r =
      Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const double palm_t[3] = {0.1, -0.2, 0.3};
  std::vector<double> q = seed_pose(hand);
  kin.root_pose_for_palm(palm_r.data(), palm_t, nullptr, q.data());
  const auto poses = eigen_chain(hand, q.data());
  Eigen::Isometry3d palm_in_link = Eigen::Isometry3d::Identity();
  palm_in_link.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      hand.palm.pose.rotation.data());
  palm_in_link.translation() = Eigen::Vector3d(hand.palm.pose.translation.data());
  const Eigen::Isometry3d palm = poses[hand.palm.link] * palm_in_link;
  EXPECT_LT((palm.linear() - Eigen::Matrix3d(palm_r)).norm(), 1e-12);
  EXPECT_LT((palm.translation() - Eigen::Vector3d(palm_t)).norm(), 1e-12);
  EXPECT_NEAR(Eigen::Vector4d(q[3], q[4], q[5], q[6]).norm(), 1.0, 1e-15);
}

TEST(Kinematics, RejectsBadModelsAndFingerIndices) {
  HandModel hand = testing::make_test_hand();
  hand.joints[1].axis = {0, 0, 0};
  EXPECT_THAT([&] { Kinematics kin(hand, "hands/x.json:"); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("hands/x.json: joints[1] (slide): axis must be a unit vector")));
  const Kinematics kin(testing::make_test_hand());
  KinematicsState state;
  const std::vector<double> q = seed_pose(kin.model());
  EXPECT_THROW(kin.forward(q.data(), 1, {2}, state), Error);
}

}  // namespace
}  // namespace dexwrench
