// The CUDA kernels of every energy against its CPU evaluate: the same random batch
// (rounded to float, so that both backends see the same inputs) through evaluate (double)
// and evaluate_cuda (float); costs and every gradient buffer must agree to 1e-4 relative
// to the buffer's largest magnitude. Outputs are poisoned with NaN first, so that a cost
// the kernels never write fails; gradient buffers start at zero (as the composer leaves
// them), so that a write into a buffer the CPU leaves alone fails too. A second call
// checks that gradients are added (exactly twice the first) and that costs are
// deterministic, a third that the cost without gradient is the same.
//
// The EnergyCuda tests skip without a CUDA device. EnergyCudaShared runs everywhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../../core/src/test_hand.h"
#include "contact_model_checks.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/energy.h"
#include "dexwrench/gws.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "dexwrench/task.h"
#include "pcf.h"
#include "sfc.h"
#include "task_energy.h"
#include "task_kernels.cuh"

namespace dexwrench::plugins {
void register_energy_distance(Registry& registry);
void register_energy_penetration(Registry& registry);
void register_energy_self_penetration(Registry& registry);
void register_energy_joint_limits(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench {
namespace {

constexpr double kTolerance = 1e-4;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

#define SKIP_WITHOUT_CUDA()                                                                      \
  if (!cuda_available())                                                                         \
  GTEST_SKIP() << "no CUDA device: " << cuda_device_description()

// The test hand of core/src/test_hand.h with four fingers (m up to 4), 7 spheres, 4 dofs.
HandModel four_finger_hand() {
  HandModel hand = testing::make_test_hand();
  hand.fingers.push_back({"middle", 2, {0.0, 0.0, 0.01}, 0.009});
  hand.fingers.push_back({"ring", 4, {0.0, 0.0, 0.01}, 0.006});
  return hand;
}

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// One random batch on the host, every value exactly representable in float.
struct HostBatch {
  std::int64_t B = 0;
  int m = 0, S = 0, T = 0, D = 0;
  std::vector<double> q, x, p, n, d, c, r, sd;  // layouts as PoseBatch

  PoseBatch view() const {
    PoseBatch poses;
    poses.batch = B;
    poses.contacts = m;
    poses.spheres = S;
    poses.tangent = T;
    poses.q = q.data();
    poses.contact_points = x.data();
    poses.surface_points = p.data();
    poses.surface_normals = n.data();
    poses.contact_distance = d.data();
    poses.sphere_centres = c.data();
    poses.sphere_radii = r.data();
    poses.sphere_distance = sd.data();
    return poses;
  }
};

// Contacts on a sphere of radius 4 cm (inward normals), contact points near them,
// signed distances in [-5, 30] mm, sphere centres in a 5 cm cube (many pairs overlap),
// sphere distances in [-10, 30] mm, joints up to 0.1 beyond their limits.
HostBatch random_batch(const Kinematics& kinematics, int m, std::int64_t B, std::uint64_t seed) {
  const HandModel& hand = kinematics.model();
  HostBatch h;
  h.B = B;
  h.m = m;
  h.S = kinematics.sphere_count();
  h.T = kinematics.tangent_size();
  h.D = kinematics.q_size();
  Rng rng(seed);
  for (std::int64_t b = 0; b < B; ++b) {
    double quat[4], len = 0;
    for (double& v : quat) {
      v = rng.normal();
      len += v * v;
    }
    for (int j = 0; j < 3; ++j) h.q.push_back(0.1 * rng.normal());
    for (double v : quat) h.q.push_back(v / std::sqrt(len));
    for (const HandDof& dof : hand.dofs)
      h.q.push_back(dof.lower - 0.1 + rng.uniform() * (dof.upper - dof.lower + 0.2));
    std::vector<double> p, n;
    testing::sphere_contacts(m, mix_seed(seed, b), p, n, 0.04);
    for (int i = 0; i < 3 * m; ++i) {
      h.p.push_back(p[i]);
      h.n.push_back(n[i]);
      h.x.push_back(p[i] + 0.01 * rng.normal());
    }
    for (int i = 0; i < m; ++i) h.d.push_back(-0.005 + 0.035 * rng.uniform());
    for (int s = 0; s < h.S; ++s) {
      for (int j = 0; j < 3; ++j) h.c.push_back(-0.025 + 0.05 * rng.uniform());
      h.sd.push_back(-0.01 + 0.04 * rng.uniform());
    }
  }
  for (const CollisionSphere& sphere : hand.spheres) h.r.push_back(sphere.radius);
  for (std::vector<double>* v : {&h.q, &h.x, &h.p, &h.n, &h.d, &h.c, &h.r, &h.sd})
    for (double& value : *v) value = to_float(value);
  return h;
}

std::vector<float> as_float(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

// The batch on the device.
struct DeviceBatch {
  DeviceArray<float> q, x, p, n, d, c, r, sd;
  DevicePoseBatch poses;

  explicit DeviceBatch(const HostBatch& h) {
    q.upload(as_float(h.q));
    x.upload(as_float(h.x));
    p.upload(as_float(h.p));
    n.upload(as_float(h.n));
    d.upload(as_float(h.d));
    c.upload(as_float(h.c));
    r.upload(as_float(h.r));
    sd.upload(as_float(h.sd));
    poses.batch = h.B;
    poses.contacts = h.m;
    poses.spheres = h.S;
    poses.tangent = h.T;
    poses.ambient = h.D;
    poses.q = q.data();
    poses.contact_points = x.data();
    poses.surface_points = p.data();
    poses.surface_normals = n.data();
    poses.contact_distance = d.data();
    poses.sphere_centres = c.data();
    poses.sphere_radii = r.data();
    poses.sphere_distance = sd.data();
  }
};

// The seven gradient buffers, by name, with their sizes.
const char* const kBuffers[7] = {"contact_points", "surface_points", "surface_normals", "contact_distance",
                                 "sphere_centres", "sphere_distance", "tangent"};

std::vector<std::int64_t> buffer_sizes(const HostBatch& h) {
  return {3 * h.m * h.B, 3 * h.m * h.B, 3 * h.m * h.B, h.m * h.B, 3 * h.S * h.B, h.S * h.B, h.T * h.B};
}

struct HostGradient {
  std::vector<std::vector<double>> buffers;
  explicit HostGradient(const HostBatch& h) {
    for (std::int64_t size : buffer_sizes(h)) buffers.emplace_back(size, 0.0);
  }
  PoseBatchGradient view() {
    return {buffers[0].data(), buffers[1].data(), buffers[2].data(), buffers[3].data(),
            buffers[4].data(), buffers[5].data(), buffers[6].data()};
  }
};

struct DeviceGradient {
  std::vector<std::int64_t> sizes;
  DeviceArray<float> buffers[7];
  explicit DeviceGradient(const HostBatch& h) : sizes(buffer_sizes(h)) {
    for (int i = 0; i < 7; ++i) buffers[i].upload(std::vector<float>(sizes[i], 0.0f));
  }
  DevicePoseBatchGradient view() {
    return {buffers[0].data(), buffers[1].data(), buffers[2].data(), buffers[3].data(),
            buffers[4].data(), buffers[5].data(), buffers[6].data()};
  }
  std::vector<float> download(int i) const { return buffers[i].download(sizes[i]); }
};

double max_abs(const std::vector<double>& v) {
  double best = 0;
  for (double x : v) best = std::max(best, std::abs(x));
  return best;
}

// max |gpu - cpu| / max |cpu| (infinite for a NaN; for an all-zero reference, 0 only when
// the GPU values are exactly zero too).
double relative_difference(const std::vector<double>& cpu, const std::vector<float>& gpu) {
  double diff = 0;
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    if (!std::isfinite(gpu[i])) return std::numeric_limits<double>::infinity();
    diff = std::max(diff, std::abs(static_cast<double>(gpu[i]) - cpu[i]));
  }
  const double scale = max_abs(cpu);
  if (scale == 0) return diff == 0 ? 0 : std::numeric_limits<double>::infinity();
  return diff / scale;
}

// `touched`: the gradient buffers this energy writes (their CPU values must not all vanish,
// or the comparison would prove nothing); every other buffer must stay zero.
void expect_cuda_matches_cpu(Energy& energy, const SynthesisSetup& setup, const HostBatch& h,
                             const std::vector<std::string>& touched, double tolerance = kTolerance) {
  energy.prepare(setup);
  ASSERT_TRUE(energy.prepare_cuda(setup, h.B + 3));

  // CPU reference, double.
  const PoseBatch poses = h.view();
  std::vector<double> cost(h.B, kNaN);
  HostGradient grad(h);
  PoseBatchGradient grad_view = grad.view();
  energy.evaluate(poses, cost.data(), &grad_view);
  ASSERT_GT(max_abs(cost), 0.0) << "the reference costs all vanish: the batch tests nothing";
  for (int i = 0; i < 7; ++i) {
    const bool written = std::find(touched.begin(), touched.end(), kBuffers[i]) != touched.end();
    if (written) {
      ASSERT_GT(max_abs(grad.buffers[i]), 0.0) << kBuffers[i] << ": the reference gradient vanishes";
    }
  }

  // GPU, float, with the gradient.
  DeviceBatch device(h);
  DeviceGradient device_grad(h);
  DevicePoseBatchGradient device_grad_view = device_grad.view();
  DeviceArray<float> device_cost;
  device_cost.upload(std::vector<float>(h.B, std::nanf("")));
  DeviceStream stream;
  energy.evaluate_cuda(device.poses, device_cost.data(), &device_grad_view, stream.get());
  stream.synchronize();
  const std::vector<float> gpu_cost = device_cost.download(h.B);
  EXPECT_LT(relative_difference(cost, gpu_cost), tolerance) << "cost";
  std::vector<std::vector<float>> first(7);
  for (int i = 0; i < 7; ++i) {
    first[i] = device_grad.download(i);
    EXPECT_LT(relative_difference(grad.buffers[i], first[i]), tolerance) << "gradient " << kBuffers[i];
  }

  // Again into the same buffers: gradients add up, costs are overwritten and deterministic.
  device_cost.upload(std::vector<float>(h.B, std::nanf("")));
  energy.evaluate_cuda(device.poses, device_cost.data(), &device_grad_view, stream.get());
  stream.synchronize();
  const std::vector<float> again = device_cost.download(h.B);
  for (std::int64_t b = 0; b < h.B; ++b) EXPECT_EQ(again[b], gpu_cost[b]) << "cost of pose " << b << ", second call";
  for (int i = 0; i < 7; ++i) {
    const std::vector<double> twice(first[i].begin(), first[i].end());
    std::vector<double> doubled(twice.size());
    for (std::size_t j = 0; j < twice.size(); ++j) doubled[j] = 2 * twice[j];
    EXPECT_LT(relative_difference(doubled, device_grad.download(i)), 1e-6) << "gradient " << kBuffers[i]
                                                                            << " after a second call";
  }

  // Cost only.
  device_cost.upload(std::vector<float>(h.B, std::nanf("")));
  energy.evaluate_cuda(device.poses, device_cost.data(), nullptr, stream.get());
  stream.synchronize();
  const std::vector<double> with_gradient(gpu_cost.begin(), gpu_cost.end());
  EXPECT_LT(relative_difference(with_gradient, device_cost.download(h.B)), 1e-6) << "cost without gradient";
}

// Everything a SynthesisSetup refers to.
struct RunSetup {
  Kinematics kinematics{four_finger_hand()};
  std::vector<int> fingers;
  TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0.5}, 30);
  Friction friction{0.5, 0.0};
  std::unique_ptr<ContactModel> contact = std::make_unique<PcfModel>(15 * M_PI / 180);
  Directions directions = sample_directions(300, 7);  // not a multiple of any block size
  bool normalize = true;

  explicit RunSetup(int m) {
    for (int i = 0; i < m; ++i) fingers.push_back(i);
  }
  SynthesisSetup get() const {
    return {kinematics.model(), kinematics, fingers, tws, friction, *contact, directions, normalize};
  }
};

std::unique_ptr<Energy> create(const nlohmann::json& block) {
  Registry registry;
  plugins::register_energy_distance(registry);
  plugins::register_energy_penetration(registry);
  plugins::register_energy_self_penetration(registry);
  plugins::register_energy_joint_limits(registry);
  return registry.create<Energy>(block, "energy_cuda_test");
}

TEST(EnergyCuda, DistanceSphereMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(4);
  const HostBatch h = random_batch(s.kinematics, 4, 300, 1);
  expect_cuda_matches_cpu(*create({{"type", "energy.distance"}, {"gap", 0.002}}), s.get(), h, {"contact_distance"});
}

TEST(EnergyCuda, DistanceCenterMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(3);
  const HostBatch h = random_batch(s.kinematics, 3, 300, 2);
  expect_cuda_matches_cpu(*create({{"type", "energy.distance"}, {"target", "center"}}), s.get(), h,
                          {"contact_points", "surface_points"});
}

// Kinks: max(0, depth) at depth = 0; with random distances no sphere lies within float
// rounding (1e-9 m) of one.
TEST(EnergyCuda, PenetrationMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(2);
  const HostBatch h = random_batch(s.kinematics, 2, 300, 3);
  expect_cuda_matches_cpu(*create({{"type", "energy.penetration"}, {"margin", 0.002}}), s.get(), h,
                          {"sphere_distance"});
}

// Kinks: |c_i - c_j| = reach; as above, no random pair lies within rounding of one.
TEST(EnergyCuda, SelfPenetrationMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(2);
  const HostBatch h = random_batch(s.kinematics, 2, 300, 4);
  expect_cuda_matches_cpu(*create({{"type", "energy.self_penetration"}}), s.get(), h, {"sphere_centres"});
}

TEST(EnergyCuda, JointLimitsMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(2);
  const HostBatch h = random_batch(s.kinematics, 2, 300, 5);
  expect_cuda_matches_cpu(*create({{"type", "energy.joint_limits"}, {"margin", 0.05}}), s.get(), h, {"tangent"});
}

// ---- task energies --------------------------------------------------------------------

// The relaxation profile (core relaxation.h) has kinks in theta at delta, alpha - delta
// and alpha: a direction whose theta lies within float rounding of one may take the other
// branch on the GPU, and its gradient term jumps (by about 1/K of the gradient, far above
// 1e-4). The smallest distance of theta to a kink over every contact and direction of one
// pose, computed here as the models do (pcf_kernels.cuh, sfc_kernels.cuh), lets the tests
// redraw such poses instead of loosening the tolerance.
double kink_margin(const double* p, const double* n, int m, bool normalize, const Directions& u,
                   const Friction& f, bool soft, double delta) {
  double center[3], scale, best = std::numeric_limits<double>::infinity();
  task_terms::normalization_frame(p, m, normalize, center, scale);
  std::vector<double> pn(3 * m);
  task_terms::apply_normalization(center, scale, p, m, pn.data());
  const std::int64_t K = u.count;
  for (int i = 0; i < m; ++i) {
    const Vec3<double> P = load3(&pn[3 * i]), N = load3(n + 3 * i);
    for (std::int64_t k = 0; k < K; ++k) {
      const Vec3<double> uf{u.values[k], u.values[K + k], u.values[2 * K + k]};
      const Vec3<double> ut{u.values[3 * K + k], u.values[4 * K + k], u.values[5 * K + k]};
      const Vec3<double> z = uf + cross(ut, P);
      const double a = dot(N, z), bt = norm(z - a * N), y4 = soft ? dot(N, ut) : 0.0;
      const double q = std::sqrt(bt * bt + y4 * y4);
      const double R = std::sqrt(f.mu * f.mu * bt * bt + f.torsional * f.torsional * y4 * y4);
      const double alpha = M_PI / 2 + (soft ? std::atan2(R, q) : std::atan(f.mu));
      const double theta = std::atan2(q, a);
      for (double kink : {delta, alpha - delta, alpha}) best = std::min(best, std::abs(theta - kink));
    }
  }
  return best;
}

// random_batch, with the contacts of poses near a kink drawn again.
HostBatch task_batch(const RunSetup& s, int m, std::int64_t B, std::uint64_t seed, bool soft, double delta) {
  HostBatch h = random_batch(s.kinematics, m, B, seed);
  for (std::int64_t b = 0; b < B; ++b) {
    double* p = &h.p[3 * m * b];
    double* n = &h.n[3 * m * b];
    int tries = 0;
    while (kink_margin(p, n, m, s.normalize, s.directions, s.friction, soft, delta) < 1e-4) {
      EXPECT_LT(++tries, 100) << "no kink-free contacts for pose " << b;
      if (tries >= 100) break;
      std::vector<double> pp, nn;
      testing::sphere_contacts(m, mix_seed(seed + 1000, 100 * b + tries), pp, nn, 0.04);
      for (int i = 0; i < 3 * m; ++i) {
        p[i] = to_float(pp[i]);
        n[i] = to_float(nn[i]);
      }
    }
  }
  return h;
}

TEST(EnergyCuda, TaskCosinePcfMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(4);
  const HostBatch h = task_batch(s, 4, 300, 11, false, 15 * M_PI / 180);
  TaskEnergy energy(TaskDistance::kCosine);
  expect_cuda_matches_cpu(energy, s.get(), h, {"surface_points", "surface_normals"});
}

TEST(EnergyCuda, TaskCosineSfcMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  RunSetup s(4);
  s.contact = std::make_unique<SfcModel>(10 * M_PI / 180);
  s.friction = {0.5, 0.2};
  const HostBatch h = task_batch(s, 4, 300, 12, true, 10 * M_PI / 180);
  TaskEnergy energy(TaskDistance::kCosine);
  expect_cuda_matches_cpu(energy, s.get(), h, {"surface_points", "surface_normals"});
}

TEST(EnergyCuda, TaskL2WithoutNormalizationMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  RunSetup s(3);
  s.normalize = false;
  s.tws = make_tws({1, 0, 0, 0, 0, 0}, 180);
  const HostBatch h = task_batch(s, 3, 300, 13, false, 15 * M_PI / 180);
  TaskEnergy energy(TaskDistance::kL2);
  expect_cuda_matches_cpu(energy, s.get(), h, {"surface_points", "surface_normals"});
}

// One contact: the normalization only centres it (scale 1), so dE/dp vanishes exactly.
TEST(EnergyCuda, TaskCosineOneContactMatchesCpu) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(1);
  const HostBatch h = task_batch(s, 1, 300, 14, false, 15 * M_PI / 180);
  TaskEnergy energy(TaskDistance::kCosine);
  expect_cuda_matches_cpu(energy, s.get(), h, {"surface_normals"});
}

TEST(EnergyCuda, TaskRefusesMoreThanItsPreparedBatch) {
  SKIP_WITHOUT_CUDA();
  const RunSetup s(2);
  const HostBatch h = random_batch(s.kinematics, 2, 8, 15);
  TaskEnergy energy(TaskDistance::kCosine);
  energy.prepare(s.get());
  ASSERT_TRUE(energy.prepare_cuda(s.get(), 4));
  DeviceBatch device(h);
  DeviceArray<float> cost(h.B);
  DeviceStream stream;
  try {
    energy.evaluate_cuda(device.poses, cost.data(), nullptr, stream.get());
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("prepared for 4"), std::string::npos) << e.what();
  }
}

// ---- the shared arithmetic (runs without CUDA) ------------------------------------------

// The task energies' normalization (task_kernels.cuh, shared with the kernels) is gws.h's
// to the last bit, so that the CPU results did not change.
TEST(EnergyCudaShared, NormalizationMatchesGwsBitForBit) {
  for (int m = 1; m <= 5; ++m)
    for (bool normalize : {true, false}) {
      std::vector<double> p, n;
      testing::sphere_contacts(m, 20 + m, p, n, 0.04);
      std::vector<double> g(3 * m);
      Rng rng(30 + m);
      for (double& x : g) x = rng.normal();
      const Normalization frame = normalization_of(p.data(), m, normalize);
      std::vector<double> out(3 * m), g_out(3 * m);
      apply_normalization(frame, p.data(), m, out.data());
      normalization_vjp(p.data(), m, normalize, g.data(), g_out.data());

      double center[3], scale;
      task_terms::normalization_frame(p.data(), m, normalize, center, scale);
      std::vector<double> shared_out(3 * m), shared_g(3 * m, 0.0);
      task_terms::apply_normalization(center, scale, p.data(), m, shared_out.data());
      task_terms::add_normalization_vjp(p.data(), m, normalize, g.data(), shared_g.data());
      EXPECT_EQ(scale, frame.scale) << "m " << m;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(center[c], frame.center[c]) << "m " << m;
      for (int i = 0; i < 3 * m; ++i) {
        EXPECT_EQ(shared_out[i], out[i]) << "m " << m << " normalize " << normalize << " entry " << i;
        EXPECT_EQ(shared_g[i], g_out[i]) << "m " << m << " normalize " << normalize << " entry " << i;
      }
    }
  // Coincident contacts: scale 1, as gws.h.
  const std::vector<double> same = {0.01, 0.02, 0.03, 0.01, 0.02, 0.03};
  double center[3], scale;
  task_terms::normalization_frame(same.data(), 2, true, center, scale);
  EXPECT_EQ(scale, normalization_of(same.data(), 2, true).scale);
}

}  // namespace
}  // namespace dexwrench
