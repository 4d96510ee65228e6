// energy.bodex_qp: the QP against an independent solver on hand-made cases (faithfulness),
// the envelope gradient against central differences, the wrench sets, bad keys, and the
// CUDA kernels against the CPU loop (skipped without a GPU).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "../../core/src/test_hand.h"
#include "bodex_qp.h"
#include "bodex_qp_device_case.h"
#include "contact_model_checks.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "dexwrench/task.h"
#include "pcf.h"

namespace dexwrench::plugins {
void register_energy_bodex_qp(Registry& registry);
}

namespace dexwrench {
namespace {

using ::testing::HasSubstr;

// The test hand with five fingers named as Shadow's (the default pressure constraints name them).
HandModel five_finger_hand() {
  HandModel hand = testing::make_test_hand();
  hand.fingers.push_back({"middle", 2, {0.0, 0.0, 0.01}, 0.009});
  hand.fingers.push_back({"ring", 4, {0.0, 0.0, 0.01}, 0.006});
  hand.fingers.push_back({"little", 4, {0.0, 0.01, 0.01}, 0.006});
  return hand;
}

// Everything a SynthesisSetup refers to; the first m fingers in contact order.
struct RunSetup {
  Kinematics kinematics{five_finger_hand()};
  std::vector<int> fingers;
  TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0}, 180);
  Friction friction{0.5, 0.0};
  std::unique_ptr<ContactModel> contact = std::make_unique<PcfModel>(15 * M_PI / 180);
  Directions directions = sample_directions(16, 3);

  explicit RunSetup(int m) {
    for (int i = 0; i < m; ++i) fingers.push_back(i);
  }
  SynthesisSetup get() const { return {kinematics.model(), kinematics, fingers, tws, friction, *contact, directions, true}; }
};

std::unique_ptr<BodexQpEnergy> create(const nlohmann::json& block, const RunSetup& setup) {
  Registry registry;
  plugins::register_energy_bodex_qp(registry);
  std::unique_ptr<Energy> energy = registry.create<Energy>(block, "bodex_qp_test");
  auto* bodex = dynamic_cast<BodexQpEnergy*>(energy.get());
  EXPECT_NE(bodex, nullptr);
  energy.release();
  std::unique_ptr<BodexQpEnergy> out(bodex);
  out->prepare(setup.get());
  return out;
}

// ---- an independent solver: ADMM (the method of BODex's ReLU-QP), written from BODex's
// formulation (qp.py: variables [f, k], Q = [G, -t]'[G, -t] + 0.01 on the pressures, rows
// l <= A x <= u), with Eigen, sharing no code with the plugin. ----------------------------------

struct Reference {
  double value = 0;      // |G f - k t|^2 + regularization at the solution
  double residual = 0;   // |G f - k t|
  Eigen::VectorXd x;     // [f (3m), k]
};

Eigen::Matrix3d frame_of(const Eigen::Vector3d& n) {
  // BODex utils_1axis_to_3axes: axis_1 from e_y (e_z when |n.e_y| > 0.99), axis_2 = n x axis_1.
  const Eigen::Vector3d base = std::abs(n.y()) > 0.99 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d a1 = (base - base.dot(n) * n).normalized();
  Eigen::Matrix3d axes;
  axes << n, a1, n.cross(a1);
  return axes;
}

Reference admm_reference(const std::vector<double>& rho, const std::vector<double>& normals, const double* t6,
                         const bodex::QpParams& q) {
  const int m = q.m, nf = 3 * m, nx = nf + 1;
  Eigen::MatrixXd Gt(6, nx);  // [G, -t]
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d r(rho[3 * i], rho[3 * i + 1], rho[3 * i + 2]);
    const Eigen::Matrix3d axes = frame_of(Eigen::Vector3d(normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]));
    for (int j = 0; j < 3; ++j) {
      Gt.block<3, 1>(0, 3 * i + j) = axes.col(j);
      Gt.block<3, 1>(3, 3 * i + j) = r.cross(Eigen::Vector3d(axes.col(j)));
    }
  }
  for (int c = 0; c < 6; ++c) Gt(c, nf) = -t6[c];
  Eigen::MatrixXd P = 2 * Gt.transpose() * Gt;
  for (int a = 0; a < nf; ++a) P(a, a) += 2 * (a % 3 == 0 ? q.pressure_weight : q.tangent_weight);
  // Rows: 8 facets per contact (u = 0), the pressure box, k pinned (l = u = beta), the groups.
  const int nc = 8 * m + m + 1 + q.groups;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nc, nx);
  Eigen::VectorXd l(nc), u(nc);
  const double inf = std::numeric_limits<double>::infinity();
  int row = 0;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < m; ++i) {
      const double angle = j * 2 * M_PI / 8;
      A(row, 3 * i) = -q.mu;
      A(row, 3 * i + 1) = std::sin(angle);
      A(row, 3 * i + 2) = std::cos(angle);
      l(row) = -inf;
      u(row++) = 0;
    }
  for (int i = 0; i < m; ++i) {
    A(row, 3 * i) = 1;
    l(row) = q.pressure_min;
    u(row++) = q.pressure_max;
  }
  A(row, nf) = 1;
  l(row) = u(row) = q.beta;
  ++row;
  for (int g = 0; g < q.groups; ++g) {
    for (int i = 0; i < m; ++i)
      if (q.group_mask[g] & (1u << i)) A(row, 3 * i) = 1;
    l(row) = q.group_min[g];
    u(row++) = inf;
  }
  // OSQP-style ADMM iterations, many of them: a reference, not a fast solver.
  const double sigma = 1e-9, step = 0.5;
  const Eigen::LLT<Eigen::MatrixXd> llt(P + sigma * Eigen::MatrixXd::Identity(nx, nx) + step * A.transpose() * A);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx), z = Eigen::VectorXd::Zero(nc), y = Eigen::VectorXd::Zero(nc);
  for (int it = 0; it < 60000; ++it) {
    x = llt.solve(sigma * x + A.transpose() * (step * z - y));
    const Eigen::VectorXd Ax = A * x;
    const Eigen::VectorXd z_new = (Ax + y / step).cwiseMax(l).cwiseMin(u);
    y += step * (Ax - z_new);
    z = z_new;
  }
  // Project onto the pinned k and the bounds that ADMM meets only to its tolerance.
  x(nf) = q.beta;
  Reference out;
  out.x = x;
  const Eigen::VectorXd r = Gt * x;
  out.residual = r.norm();
  out.value = 0.5 * x.dot(P * x);
  return out;
}

// A box of half-sizes (3, 3, 4) cm, contacts on its faces with their inward normals.
struct BoxCase {
  std::vector<double> p, n;
};

BoxCase box_case(int m) {
  // Thumb on -x pushing +x, fingers on +x (index, middle), and on +-y: a hand-made grasp.
  const double pts[5][3] = {{-0.03, 0.0, 0.0}, {0.03, 0.01, 0.015}, {0.03, -0.01, -0.015}, {0.0, 0.03, 0.02}, {0.005, -0.03, -0.02}};
  const double nrm[5][3] = {{1, 0, 0}, {-1, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 1, 0}};
  BoxCase c;
  for (int i = 0; i < m; ++i)
    for (int k = 0; k < 3; ++k) {
      c.p.push_back(pts[i][k]);
      c.n.push_back(nrm[i][k]);
    }
  return c;
}

TEST(BodexQp, ForceClosureSetIsBodexs) {
  const std::vector<double> t = bodex_force_closure_wrenches();
  ASSERT_EQ(t.size(), 36u);
  for (int w = 0; w < 6; ++w) {
    double len = 0;
    for (int c = 0; c < 6; ++c) len += t[6 * w + c] * t[6 * w + c];
    EXPECT_DOUBLE_EQ(len, 1.0);
    for (int c = 3; c < 6; ++c) EXPECT_EQ(t[6 * w + c], 0.0) << "BODex's force-closure set has zero torque";
  }
}

TEST(BodexQp, TaskSetIsTheConeAroundW) {
  const double w[6] = {0, 0, 0, 0, 0, 1};
  EXPECT_EQ(bodex_task_wrenches(w, 0).size(), 6u);
  const std::vector<double> cone = bodex_task_wrenches(w, 15 * M_PI / 180);
  ASSERT_EQ(cone.size(), 6u * 11);  // w and 2 x 5 boundary directions
  for (int k = 1; k < 11; ++k) {
    double dot = 0, len = 0;
    for (int c = 0; c < 6; ++c) {
      dot += cone[6 * k + c] * w[c];
      len += cone[6 * k + c] * cone[6 * k + c];
    }
    EXPECT_NEAR(len, 1.0, 1e-12);
    EXPECT_NEAR(dot, std::cos(15 * M_PI / 180), 1e-12) << "boundary wrench " << k;
  }
  EXPECT_EQ(bodex_task_wrenches(w, M_PI).size(), 6u * 12);  // and -w above 90 degrees
}

// Faithfulness: the QP's value, residual and forces on hand-made box grasps against the
// independent ADMM solve, for every wrench of BODex's force-closure set.
TEST(BodexQp, MatchesAnIndependentSolverOnABoxGrasp) {
  double worst_value = 0, worst_residual = 0, worst_pressure = 0;
  for (const int m : {3, 4, 5}) {
    const RunSetup setup(m);
    const auto energy = create({{"type", "energy.bodex_qp"}, {"center", {0, 0, 0}}, {"length", 0.0583}}, setup);
    const BoxCase box = box_case(m);
    std::vector<double> rho(3 * m);
    for (int i = 0; i < 3 * m; ++i) rho[i] = box.p[i] / 0.0583;
    const std::vector<double>& t = energy->wrenches();
    const int W = static_cast<int>(t.size() / 6);
    std::vector<double> forces(3 * m * W);
    int unsolved = 0;
    const double mean = energy->evaluate_pose(box.p.data(), box.n.data(), nullptr, nullptr, forces.data(), &unsolved);
    EXPECT_EQ(unsolved, 0);
    double reference_mean = 0;
    for (int w = 0; w < W; ++w) {
      const Reference ref = admm_reference(rho, box.n, &t[6 * w], energy->params());
      reference_mean += ref.value / W;
      // Our residual at our forces, computed here from the forces alone.
      Eigen::VectorXd ours(3 * m + 1);
      for (int a = 0; a < 3 * m; ++a) ours(a) = forces[3 * m * w + a];
      ours(3 * m) = energy->params().beta;
      double value = 0;
      Eigen::VectorXd r = Eigen::VectorXd::Zero(6);
      for (int i = 0; i < m; ++i) {
        const Eigen::Matrix3d axes = frame_of(Eigen::Vector3d(box.n[3 * i], box.n[3 * i + 1], box.n[3 * i + 2]));
        const Eigen::Vector3d F = axes * ours.segment<3>(3 * i);
        const Eigen::Vector3d arm(rho[3 * i], rho[3 * i + 1], rho[3 * i + 2]);
        r.head<3>() += F;
        r.tail<3>() += arm.cross(F);
        value += energy->params().pressure_weight * ours(3 * i) * ours(3 * i) +
                 energy->params().tangent_weight * (ours(3 * i + 1) * ours(3 * i + 1) + ours(3 * i + 2) * ours(3 * i + 2));
      }
      for (int c = 0; c < 6; ++c) r(c) -= energy->params().beta * t[6 * w + c];
      value += r.squaredNorm();
      worst_value = std::max(worst_value, std::abs(value - ref.value) / std::max(1.0, ref.value));
      worst_residual = std::max(worst_residual, std::abs(r.norm() - ref.residual));
      for (int i = 0; i < m; ++i) worst_pressure = std::max(worst_pressure, std::abs(ours(3 * i) - ref.x(3 * i)));
      EXPECT_NEAR(r.norm(), ref.residual, 1e-6) << m << " contacts, wrench " << w;
      EXPECT_NEAR(value, ref.value, 1e-8 * std::max(1.0, ref.value)) << m << " contacts, wrench " << w;
      // The forces themselves, where the QP pins them (pressures carry a 0.01 weight).
      for (int i = 0; i < m; ++i)
        EXPECT_NEAR(ours(3 * i), ref.x(3 * i), 1e-4) << m << " contacts, wrench " << w << ", pressure " << i;
    }
    EXPECT_NEAR(mean, reference_mean, 1e-8 * std::max(1.0, reference_mean));
    // A grasp that resists every unit force is what the energy rewards: 5 contacts do better than 3.
    if (m == 3) {
      EXPECT_GT(mean, 1e-3) << "three contacts in a plane cannot resist +-z forces";
    }
    std::printf("box, %d contacts: energy %.6g (ADMM %.6g)\n", m, mean, reference_mean);
  }
  std::printf("against ADMM, worst: value %.2g (relative), residual %.2g, pressure %.2g\n", worst_value,
              worst_residual, worst_pressure);
}

// The same check on random contacts with the task's wrench set and the contacts' own frame.
TEST(BodexQp, MatchesAnIndependentSolverOnRandomContacts) {
  RunSetup setup(4);
  setup.tws = make_tws({0.3, 0, 1, 0, 0.2, 0}, 30);
  const auto energy = create({{"type", "energy.bodex_qp"}, {"wrenches", "task"}, {"mu", 0.3}}, setup);
  Rng rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> p, n;
    testing::sphere_contacts(4, 100 + trial, p, n, 0.04);
    std::vector<double> rho(12);
    double center[3] = {0, 0, 0};
    bodex::torque_frame(p.data(), 4, center, 0, rho.data());
    const std::vector<double>& t = energy->wrenches();
    const int W = static_cast<int>(t.size() / 6);
    double reference = 0;
    for (int w = 0; w < W; ++w) reference += admm_reference(rho, n, &t[6 * w], energy->params()).value / W;
    int unsolved = 0;
    const double ours = energy->evaluate_pose(p.data(), n.data(), nullptr, nullptr, nullptr, &unsolved);
    EXPECT_EQ(unsolved, 0);
    EXPECT_NEAR(ours, reference, 1e-8 * std::max(1.0, reference)) << "trial " << trial;
  }
}

// The envelope gradient against central differences of the energy, in p and n (n as a free
// vector: the energy uses it unnormalized, as BODex does).
void expect_gradient_matches(const nlohmann::json& block, RunSetup& setup, std::uint64_t seed) {
  const int m = static_cast<int>(setup.fingers.size());
  const auto energy = create(block, setup);
  std::vector<double> p, n;
  testing::sphere_contacts(m, seed, p, n, 0.04);
  std::vector<double> gp(3 * m, 0.0), gn(3 * m, 0.0);
  const double value = energy->evaluate_pose(p.data(), n.data(), gp.data(), gn.data());
  ASSERT_GT(value, 0.0);
  const double h = 1e-7;
  double worst = 0, scale = 1e-12;
  for (std::vector<double>* v : {&p, &n}) {
    const std::vector<double>& g = v == &p ? gp : gn;
    for (int k = 0; k < 3 * m; ++k) {
      const double keep = (*v)[k];
      (*v)[k] = keep + h;
      const double up = energy->evaluate_pose(p.data(), n.data(), nullptr, nullptr);
      (*v)[k] = keep - h;
      const double down = energy->evaluate_pose(p.data(), n.data(), nullptr, nullptr);
      (*v)[k] = keep;
      const double fd = (up - down) / (2 * h);
      worst = std::max(worst, std::abs(fd - g[k]));
      scale = std::max(scale, std::abs(g[k]));
    }
  }
  EXPECT_LT(worst / scale, 1e-5) << block.dump() << ", seed " << seed;
}

TEST(BodexQp, GradientMatchesFiniteDifferences) {
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    RunSetup five(5);
    expect_gradient_matches({{"type", "energy.bodex_qp"}, {"length", 0.05}, {"center", {0.001, -0.002, 0.003}}}, five, seed);
    RunSetup three(3);
    expect_gradient_matches({{"type", "energy.bodex_qp"}}, three, seed);  // the contacts' own frame
    RunSetup task(4);
    task.tws = make_tws({0, 0, 0, 0, 0, 1}, 15);
    expect_gradient_matches({{"type", "energy.bodex_qp"}, {"wrenches", "task"}, {"mu", 0.5}}, task, seed);
  }
}

TEST(BodexQp, BatchEvaluateAddsIntoBuffersAndSkipsInactivePoses) {
  const RunSetup setup(4);
  const auto energy = create({{"type", "energy.bodex_qp"}}, setup);
  const int m = 4, B = 3;
  std::vector<double> p, n;
  for (int b = 0; b < B; ++b) {
    std::vector<double> pb, nb;
    testing::sphere_contacts(m, 40 + b, pb, nb, 0.04);
    p.insert(p.end(), pb.begin(), pb.end());
    n.insert(n.end(), nb.begin(), nb.end());
  }
  PoseBatch poses;
  poses.batch = B;
  poses.contacts = m;
  poses.surface_points = p.data();
  poses.surface_normals = n.data();
  const unsigned char active[B] = {1, 0, 1};
  poses.active = active;
  std::vector<double> cost(B, -1.0), gp(3 * m * B, 1.0), gn(3 * m * B, 1.0);
  PoseBatchGradient gradient;
  gradient.surface_points = gp.data();
  gradient.surface_normals = gn.data();
  energy->evaluate(poses, cost.data(), &gradient);
  EXPECT_EQ(cost[1], -1.0);
  for (int k = 0; k < 3 * m; ++k) {
    EXPECT_EQ(gp[3 * m + k], 1.0);
    EXPECT_EQ(gn[3 * m + k], 1.0);
  }
  std::vector<double> g0p(3 * m, 0.0), g0n(3 * m, 0.0);
  EXPECT_DOUBLE_EQ(cost[0], energy->evaluate_pose(&p[0], &n[0], g0p.data(), g0n.data()));
  for (int k = 0; k < 3 * m; ++k) EXPECT_DOUBLE_EQ(gp[k], 1.0 + g0p[k]) << "gradients are added";
}

TEST(BodexQp, RefusesBadSettings) {
  const RunSetup setup(2);
  const auto message = [&](const nlohmann::json& block) -> std::string {
    try {
      create(block, setup);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_THAT(message({{"type", "energy.bodex_qp"}, {"wrenches", "torque"}}), HasSubstr("wrenches"));
  EXPECT_THAT(message({{"type", "energy.bodex_qp"}, {"pressure_constraints", {{{"fingers", "thumb"}, {"min", 1}}}}}),
              HasSubstr("pressure_constraints[0].fingers: expected \"all\""));
  EXPECT_THAT(message({{"type", "energy.bodex_qp"}, {"pressure_constraints", {{{"fingers", {"thumb"}}, {"min", -1}}}}}),
              HasSubstr("pressure_constraints[0].min: expected a number >= 0"));
  EXPECT_THAT(message({{"type", "energy.bodex_qp"}, {"pressure_constraints", {{{"fingers", "all"}, {"min", 3}}}}}),
              HasSubstr("asks a pressure sum >= 3"));
  EXPECT_THAT(message({{"type", "energy.bodex_qp"}, {"pressure_constraints", {{{"finger", "all"}, {"min", 1}}}}}),
              HasSubstr("pressure_constraints[0]: expected {"));
}

// ---- CUDA against the CPU: same float-rounded inputs, both in double inside. ----------------

TEST(BodexQpCuda, MatchesCpu) {
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description();
  for (const int m : {2, 5}) {
    const RunSetup setup(m);
    for (const nlohmann::json& block : {nlohmann::json{{"type", "energy.bodex_qp"}},
                                        nlohmann::json{{"type", "energy.bodex_qp"}, {"length", 0.05}, {"wrenches", "task"}}}) {
      const auto energy = create(block, setup);
      const std::int64_t B = 67;
      ASSERT_TRUE(energy->prepare_cuda(setup.get(), B));
      std::vector<double> p, n;
      for (std::int64_t b = 0; b < B; ++b) {
        std::vector<double> pb, nb;
        testing::sphere_contacts(m, 500 + b, pb, nb, 0.04);
        p.insert(p.end(), pb.begin(), pb.end());
        n.insert(n.end(), nb.begin(), nb.end());
      }
      for (double& v : p) v = static_cast<float>(v);
      for (double& v : n) v = static_cast<float>(v);
      PoseBatch poses;
      poses.batch = B;
      poses.contacts = m;
      poses.surface_points = p.data();
      poses.surface_normals = n.data();
      std::vector<double> cost(B), gp(3 * m * B, 0.0), gn(3 * m * B, 0.0);
      PoseBatchGradient gradient;
      gradient.surface_points = gp.data();
      gradient.surface_normals = gn.data();
      energy->evaluate(poses, cost.data(), &gradient);

      bodex::DeviceCase device(p, n, m, B);
      DeviceStream stream;
      energy->evaluate_cuda(device.poses, device.cost.data(), &device.gradient, stream.get());
      stream.synchronize();
      const std::vector<float> gpu_cost = device.cost.download(B), gpu_gp = device.gp.download(3 * m * B),
                               gpu_gn = device.gn.download(3 * m * B);
      const auto relative = [](const std::vector<double>& cpu, const std::vector<float>& gpu) {
        double diff = 0, scale = 1e-30;
        for (std::size_t i = 0; i < cpu.size(); ++i) {
          diff = std::max(diff, std::abs(cpu[i] - gpu[i]));
          scale = std::max(scale, std::abs(cpu[i]));
        }
        return diff / scale;
      };
      EXPECT_LT(relative(cost, gpu_cost), 1e-5) << block.dump() << ", m " << m << ": cost";
      EXPECT_LT(relative(gp, gpu_gp), 1e-5) << block.dump() << ", m " << m << ": dE/dp";
      EXPECT_LT(relative(gn, gpu_gn), 1e-5) << block.dump() << ", m " << m << ": dE/dn";
    }
  }
}

}  // namespace
}  // namespace dexwrench
