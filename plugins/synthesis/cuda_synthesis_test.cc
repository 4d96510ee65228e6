// The CUDA backend of synthesis against the CPU reference: kinematics, one whole
// evaluation (cost and tangent gradient, two objects in one batch, candidate rows), and a
// whole greedy line-search run. They run where a GPU is present and skip elsewhere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "../../core/src/test_hand.h"
#include "cuda_synthesis_problem.h"
#include "dexwrench/cuda.h"
#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/hand_source.h"
#include "dexwrench/object_source.h"
#include "dexwrench/plugin_loader.h"
#include "dexwrench/registry.h"
#include "initialization.h"
#include "synthesis_problem.h"
#include "test_util.h"

namespace dexwrench {
namespace {

#define SKIP_WITHOUT_CUDA() \
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description()

// max |a - b| / max |a| over two buffers (0 for two zero buffers); NaN on either side fails.
template <class Other>
double relative_difference(const std::vector<double>& a, const std::vector<Other>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) return std::numeric_limits<double>::infinity();
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  return scale > 0 ? diff / scale : diff;
}

std::vector<float> as_float(const std::vector<double>& v) { return {v.begin(), v.end()}; }

TEST(CudaKinematics, ForwardBackwardAndRetractMatchCpu) {
  SKIP_WITHOUT_CUDA();
  const Kinematics kinematics(testing::make_test_hand());
  const std::vector<int> fingers = {0, 1};
  const int B = 257, D = kinematics.q_size(), T = kinematics.tangent_size();
  const int S = kinematics.sphere_count(), m = 2;
  const testing::KinematicsCase c = testing::make_kinematics_case(kinematics, fingers, B, 5);
  const std::vector<double>&q = c.q, &d_spheres = c.d_spheres, &d_contacts = c.d_contacts, &delta = c.delta;
  const KinematicsState& state = c.state;
  const std::vector<double>&grad = c.grad, &retracted = c.retracted;

  DeviceStream stream;
  CudaKinematics device(kinematics, fingers);
  device.reserve(B);
  DeviceArray<float> dq, dds, ddc, ddelta, dgrad(T * B), dout(D * B);
  dq.upload(as_float(q));
  dds.upload(as_float(d_spheres));
  ddc.upload(as_float(d_contacts));
  ddelta.upload(as_float(delta));
  // Poisoned outputs: an unwritten element fails.
  const std::vector<float> nan(D * B, std::numeric_limits<float>::quiet_NaN());
  dgrad.upload(nan.data(), T * B);
  dout.upload(nan.data(), D * B);
  device.forward(dq.data(), B, /*for_gradient=*/true, stream.get());
  device.backward(dds.data(), ddc.data(), dgrad.data(), B, stream.get());
  device.retract(dq.data(), ddelta.data(), dout.data(), B, stream.get());
  stream.synchronize();

  std::vector<float> spheres(3 * S * B), contacts(3 * m * B);
  device_download(spheres.data(), device.spheres(), spheres.size() * sizeof(float));
  device_download(contacts.data(), device.contacts(), contacts.size() * sizeof(float));
  EXPECT_LT(relative_difference(state.spheres, spheres), 1e-5);
  EXPECT_LT(relative_difference(state.contacts, contacts), 1e-5);
  EXPECT_LT(relative_difference(grad, dgrad.download(T * B)), 1e-4);
  EXPECT_LT(relative_difference(retracted, dout.download(D * B)), 1e-5);

  // A forward for the cost alone places the same points, and leaves nothing for a backward.
  device_memset_async(const_cast<float*>(device.spheres()), 0, spheres.size() * sizeof(float), stream.get());
  device.forward(dq.data(), B, /*for_gradient=*/false, stream.get());
  stream.synchronize();
  std::vector<float> again(3 * S * B);
  device_download(again.data(), device.spheres(), again.size() * sizeof(float));
  EXPECT_EQ(again, spheres);
  EXPECT_THROW(device.backward(dds.data(), ddc.data(), dgrad.data(), B, stream.get()), Error);
}

// A hand (Allegro unless named) on two objects, every energy, the CPU reference with the same
// queries.
struct TwoObjects {
  Registry registry;
  std::unique_ptr<Kinematics> kinematics;
  std::vector<TriangleMesh> meshes;
  std::vector<std::unique_ptr<ObjectGeometry>> geometry;
  std::vector<WeightedEnergy> energies;
  std::vector<int> fingers;
  std::unique_ptr<ContactModel> contact;
  Directions directions = sample_directions(100, 3);
  TaskWrenchSpace tws = make_tws({0, 0, 1, 0, 0, 0}, 30);
  std::unique_ptr<SynthesisSetup> setup;

  explicit TwoObjects(const std::string& name = "allegro",
                      const std::vector<std::string>& finger_names = {"thumb", "index", "middle", "ring"}) {
    load_plugins(registry, {DEXWRENCH_TEST_PLUGIN_DIR});
    const std::string hand = std::string(DEXWRENCH_SOURCE_DIR) + "/hands/" + name + "/" + name + ".json";
    kinematics = std::make_unique<Kinematics>(
        registry.create<HandSource>(nlohmann::json{{"type", "hand.urdf"}, {"path", hand}}, "t: hand")->load());
    for (const nlohmann::json& object :
         {nlohmann::json{{"type", "object.shape"}, {"shape", "sphere"}, {"radius", 0.04}},
          nlohmann::json{{"type", "object.shape"}, {"shape", "box"}, {"size", {0.05, 0.06, 0.08}}}}) {
      meshes.push_back(registry.create<ObjectSource>(object, "t: object")->meshes()[0]);
      geometry.push_back(registry
                             .create<GeometryBuilder>(nlohmann::json{{"type", "geometry.bvh"}, {"sdf_resolution", 48}},
                                                      "t: geometry")
                             ->build(meshes.back()));
    }
    fingers = find_fingers(kinematics->model(), finger_names, "t");
    contact = registry.create<ContactModel>(nlohmann::json{{"type", "contact.pcf"}, {"delta_deg", 15}}, "t: contact");
    setup = std::make_unique<SynthesisSetup>(
        SynthesisSetup{kinematics->model(), *kinematics, fingers, tws, {0.5}, *contact, directions, true});
    for (const auto& [name, weight] : std::vector<std::pair<std::string, double>>{
             {"energy.task_cosine", 1.0}, {"energy.distance", 1e6}, {"energy.penetration", 3000.0},
             {"energy.self_penetration", 100.0}, {"energy.joint_limits", 10.0}}) {
      WeightedEnergy e{name, weight, registry.create<Energy>(nlohmann::json{{"type", name}}, "t: energy")};
      e.energy->prepare(*setup);
      energies.push_back(std::move(e));
    }
  }

  // Both objects with `per` poses each, object 0 first, as one GPU batch.
  std::vector<ObjectGroup> groups(std::int64_t per) const {
    return {{geometry[0].get(), geometry[0].get(), per}, {geometry[1].get(), geometry[1].get(), per}};
  }

  // Poses near each object's surface, object 0 first.
  std::vector<double> start(std::int64_t per_object, std::uint64_t seed) const {
    std::vector<double> q;
    InitSpec init;
    for (const TriangleMesh& mesh : meshes) {
      const std::vector<double> part = initial_poses(*kinematics, mesh, init, per_object, seed);
      q.insert(q.end(), part.begin(), part.end());
    }
    return q;
  }
};

bool have_plugins() { return testing::plugin_built("geometry_bvh") && testing::plugin_built("hand_urdf"); }

// Per object, `iterations` of the CPU's greedy line search from q (object-major, `per` poses
// each): poses in contact, where the distance and penetration terms are live.
std::vector<double> optimized_on_cpu(TwoObjects& f, std::vector<double> q, std::int64_t per, int iterations) {
  const auto optimizer = f.registry.create<Optimizer>(
      nlohmann::json{{"type", "optimizer.greedy_gd"}, {"iterations", iterations}, {"monotone", false}}, "t: optimizer");
  const int D = f.kinematics->q_size();
  for (int o = 0; o < 2; ++o) {
    SynthesisProblem problem(*f.kinematics, f.fingers, *f.geometry[o], f.energies, per);
    optimizer->minimize(problem, &q[o * per * D], {});
  }
  return q;
}

// The CPU reference on two objects (`per` poses each, object-major), with the fixture's
// energies or `only` these: cost, gradient, the per-energy costs [E][B] and the contact
// queries [B][m] of every pose.
struct CpuEvaluation {
  std::vector<double> cost, grad, terms;
  std::vector<SurfacePoint> queries;
};
CpuEvaluation evaluate_on_cpu(TwoObjects& f, std::int64_t per, const std::vector<double>& q,
                              std::vector<WeightedEnergy>* only = nullptr) {
  std::vector<WeightedEnergy>& energies = only ? *only : f.energies;
  const int D = f.kinematics->q_size(), T = f.kinematics->tangent_size();
  const std::int64_t B = 2 * per;
  const std::size_t E = energies.size();
  CpuEvaluation r{std::vector<double>(B), std::vector<double>(B * T), std::vector<double>(E * B), {}};
  for (int o = 0; o < 2; ++o) {
    SynthesisProblem problem(*f.kinematics, f.fingers, *f.geometry[o], energies, per);
    problem.evaluate(&q[o * per * D], &r.cost[o * per], &r.grad[o * per * T], nullptr);
    for (std::size_t e = 0; e < E; ++e) std::copy_n(&problem.energy_costs()[e * per], per, &r.terms[e * B + o * per]);
    r.queries.insert(r.queries.end(), problem.contact_queries().begin(), problem.contact_queries().end());
  }
  return r;
}

// How much the reference moves when q moves by about float32's rounding: per pose, the
// largest change of the cost, of a gradient component and of each energy term over eight random
// tangent steps of 1e-6 (points move by about 1e-7 m). Near an optimum the weighted terms
// cancel, so the gradient is small against its curvature; at a kink (a sphere's penetration
// starting, a closest point jumping across the medial axis, a support point's argmax changing)
// rounding may land on either side. A float32 evaluation can be held to no more than this.
struct Sensitivity {
  std::vector<double> cost, grad, terms;
};
Sensitivity sensitivity_of(TwoObjects& f, std::int64_t per, const std::vector<double>& q, const CpuEvaluation& at) {
  const int T = f.kinematics->tangent_size();
  const std::int64_t B = 2 * per;
  Sensitivity s{std::vector<double>(B, 0.0), std::vector<double>(B, 0.0), std::vector<double>(at.terms.size(), 0.0)};
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::vector<double> moved(q.size()), delta(B * T);
  for (int trial = 0; trial < 8; ++trial) {
    for (double& x : delta) x = 1e-6 * normal(rng);
    f.kinematics->retract(q.data(), delta.data(), static_cast<int>(B), moved.data());
    const CpuEvaluation near = evaluate_on_cpu(f, per, moved);
    for (std::int64_t b = 0; b < B; ++b) {
      s.cost[b] = std::max(s.cost[b], std::abs(near.cost[b] - at.cost[b]));
      for (int k = 0; k < T; ++k) s.grad[b] = std::max(s.grad[b], std::abs(near.grad[b * T + k] - at.grad[b * T + k]));
    }
    for (std::size_t i = 0; i < s.terms.size(); ++i) s.terms[i] = std::max(s.terms[i], std::abs(near.terms[i] - at.terms[i]));
  }
  return s;
}

// For poses whose gradient is off: each energy's gradient alone, CPU against GPU, and the
// contact queries, printed, so that a gap says where it comes from.
void explain_gradient_gaps(TwoObjects& f, std::int64_t per, const std::vector<double>& q,
                           const std::vector<std::int64_t>& poses) {
  const std::int64_t B = 2 * per;
  const int T = f.kinematics->tangent_size(), m = static_cast<int>(f.fingers.size());
  const std::size_t E = f.energies.size();
  DeviceArray<float> dq, dcost(B), dgrad(B * T);
  dq.upload(as_float(q));
  for (std::size_t e = 0; e <= E; ++e) {  // e == E: every energy, and the queries
    std::vector<WeightedEnergy> one;
    if (e < E) one.push_back(std::move(f.energies[e]));
    std::vector<WeightedEnergy>& energies = e < E ? one : f.energies;
    const CpuEvaluation cpu = evaluate_on_cpu(f, per, q, &energies);
    const std::vector<double>& grad = cpu.grad;
    const std::vector<SurfacePoint>& queries = cpu.queries;
    CudaSynthesisProblem gpu(*f.kinematics, f.fingers, f.groups(per), energies, *f.setup);
    gpu.reserve(B);
    gpu.evaluate(dq.data(), B, dcost.data(), dgrad.data());
    const std::vector<float> g = dgrad.download(B * T);
    for (const std::int64_t b : poses) {
      double diff = 0, largest = 0;
      int at = 0;
      for (int k = 0; k < T; ++k) {
        if (std::abs(g[b * T + k] - grad[b * T + k]) > diff) diff = std::abs(g[b * T + k] - grad[b * T + k]), at = k;
        largest = std::max(largest, std::abs(grad[b * T + k]));
      }
      std::printf("    pose %lld %-24s gradient off by %.4g (coordinate %d: CPU %.6g GPU %.6g; largest %.4g)\n",
                  static_cast<long long>(b), e < E ? energies[0].name.c_str() : "all", diff, at, grad[b * T + at],
                  g[b * T + at], largest);
      if (e < E) continue;
      const CudaSynthesisProblem::HostQueries h = gpu.contact_queries_host();
      for (int i = 0; i < m; ++i) {
        const SurfacePoint& c = queries[m * b + i];
        double dp = 0, dn = 0;
        for (int k = 0; k < 3; ++k) {
          dp = std::max(dp, std::abs(c.closest[k] - h.closest[3 * (m * b + i) + k]));
          dn = std::max(dn, std::abs(c.normal[k] - h.normal[3 * (m * b + i) + k]));
        }
        std::printf("      finger %d: d CPU %.7g GPU %.7g; closest point off by %.2e, normal by %.2e\n", i, c.distance,
                    h.distance[m * b + i], dp, dn);
      }
    }
    if (e < E) f.energies[e] = std::move(one[0]);
  }
}

// Cost and gradient of every pose, two objects in one batch, two blocks of candidate rows;
// from the initial poses, or (contact) after 150 CPU iterations from them. The CPU reference
// runs at the float32-rounded poses, the GPU's input. Tolerances: relative 1e-4 (cost, each
// term: of the pose's max(|cost|, 1)) and 1e-3 (gradient: of its largest component), plus the
// reference's own sensitivity (sensitivity_of); how many poses needed that is printed.
void expect_evaluation_matches_cpu(TwoObjects& f, bool contact = false) {
  const std::int64_t per = 70, B = 2 * per;  // more poses than a block of 128 threads
  const int T = f.kinematics->tangent_size();
  const std::size_t E = f.energies.size();
  const auto rounded = [](std::vector<double> v) {
    for (double& x : v) x = static_cast<float>(x);
    return v;
  };
  // Two blocks of rows (as the line search's candidates): the second one moved a little.
  std::vector<std::vector<double>> q(2);
  q[0] = rounded(contact ? optimized_on_cpu(f, f.start(per, 7), per, 150) : f.start(per, 7));
  q[1].resize(q[0].size());
  std::vector<double> delta(B * T);
  std::mt19937 rng(1);
  std::normal_distribution<double> normal;
  for (double& x : delta) x = 0.002 * normal(rng);
  f.kinematics->retract(q[0].data(), delta.data(), static_cast<int>(B), q[1].data());
  q[1] = rounded(q[1]);
  std::vector<CpuEvaluation> cpu;
  std::vector<Sensitivity> sensitive;
  for (int block = 0; block < 2; ++block) {
    cpu.push_back(evaluate_on_cpu(f, per, q[block]));
    sensitive.push_back(sensitivity_of(f, per, q[block], cpu[block]));
  }

  // GPU: both objects in one batch; both blocks in one evaluation; room for three.
  CudaSynthesisProblem gpu(*f.kinematics, f.fingers, f.groups(per), f.energies, *f.setup);
  gpu.reserve(3 * B);
  std::vector<double> both = q[0];
  both.insert(both.end(), q[1].begin(), q[1].end());
  DeviceArray<float> dq, dcost(2 * B), dgrad(2 * B * T);
  dq.upload(as_float(both));
  const std::vector<float> nan(2 * B * T, std::numeric_limits<float>::quiet_NaN());
  // Per block: poses whose difference exceeds the plain tolerance (within the sensitivity's).
  std::int64_t sensitive_cost[2] = {0, 0}, sensitive_grad[2] = {0, 0};
  std::vector<std::int64_t> off[2];  // poses whose gradient fails, per block
  const auto check_block = [&](int block, std::int64_t rows, bool gradient) {
    const std::vector<float> gpu_cost = dcost.download(rows), gpu_grad = dgrad.download(rows * T);
    const CpuEvaluation& ref = cpu[block];
    const Sensitivity& sens = sensitive[block];
    for (std::int64_t b = 0; b < B; ++b) {
      const double c = gpu_cost[block * B + b], scale = std::max(std::abs(ref.cost[b]), 1.0);
      const double cost_diff = std::isfinite(c) ? std::abs(c - ref.cost[b]) : INFINITY;
      EXPECT_LE(cost_diff, 1e-4 * scale + sens.cost[b]) << "block " << block << " of " << rows / B << ", pose " << b;
      if (!gradient) continue;
      if (cost_diff > 1e-4 * scale) ++sensitive_cost[block];
      double grad_diff = 0, grad_max = 0;
      for (int k = 0; k < T; ++k) {
        const double g = gpu_grad[(block * B + b) * T + k], r = ref.grad[b * T + k];
        grad_diff = std::max(grad_diff, std::isfinite(g) ? std::abs(g - r) : INFINITY);
        grad_max = std::max(grad_max, std::abs(r));
      }
      EXPECT_LE(grad_diff, 1e-3 * grad_max + sens.grad[b]) << "block " << block << " pose " << b << ": "
                                                            << grad_diff << " against " << grad_max;
      if (grad_diff > 1e-3 * grad_max + sens.grad[b] && rows == 2 * B) off[block].push_back(b);
      if (grad_diff > 1e-3 * grad_max) ++sensitive_grad[block];
    }
  };
  for (const std::int64_t rows : {2 * B, B}) {
    dcost.upload(nan.data(), 2 * B);
    dgrad.upload(nan.data(), 2 * B * T);
    gpu.evaluate(dq.data(), rows, dcost.data(), dgrad.data());
    device_synchronize(gpu.stream());
    for (int block = 0; block < rows / B; ++block) check_block(block, rows, true);
  }
  for (int block = 0; block < 2; ++block)
    std::printf("  block %d: poses within the reference's sensitivity only (of %lld, over 2 evaluations): cost %lld, "
                "gradient %lld\n", block, static_cast<long long>(B), static_cast<long long>(sensitive_cost[block]),
                static_cast<long long>(sensitive_grad[block]));
  // Cost only: the same costs.
  dcost.upload(nan.data(), 2 * B);
  gpu.evaluate(dq.data(), 2 * B, dcost.data(), nullptr);
  device_synchronize(gpu.stream());
  check_block(0, 2 * B, false);
  check_block(1, 2 * B, false);

  // Per energy term, each block on its own (energy_costs_host holds the first B rows): the
  // worst difference beyond the term's sensitivity, relative to the pose's max(|cost|, 1),
  // printed, so that a gap has a name.
  for (int block = 0; block < 2; ++block) {
    dq.upload(as_float(q[block]));
    gpu.evaluate(dq.data(), B, dcost.data(), nullptr);
    const std::vector<double> terms = gpu.energy_costs_host();
    ASSERT_EQ(terms.size(), E * B);
    for (std::size_t e = 0; e < E; ++e) {
      double worst = 0, sum_cpu = 0, sum_gpu = 0;
      std::int64_t at = 0;
      for (std::int64_t b = 0; b < B; ++b) {
        const std::size_t i = e * B + b;
        sum_cpu += cpu[block].terms[i], sum_gpu += terms[i];
        const double d = std::max(0.0, std::abs(cpu[block].terms[i] - terms[i]) - sensitive[block].terms[i]) /
                         std::max(std::abs(cpu[block].cost[b]), 1.0);
        if (!(d <= worst)) worst = d, at = b;
      }
      std::printf("  block %d %-24s mean CPU %.6g GPU %.6g; worst pose %lld: %.2e\n", block, f.energies[e].name.c_str(),
                  sum_cpu / B, sum_gpu / B, static_cast<long long>(at), worst);
      EXPECT_LT(worst, 1e-4) << "block " << block << " " << f.energies[e].name << " at pose " << at;
    }
  }
  for (int block = 0; block < 2; ++block) {
    if (off[block].empty()) continue;
    std::printf("  block %d, the poses whose gradient is off, energy by energy:\n", block);
    explain_gradient_gaps(f, per, q[block], off[block]);
  }
}

TEST(CudaSynthesis, EvaluationMatchesCpuOnTwoObjectsAndCandidateRows) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f;
  expect_evaluation_matches_cpu(f);
}

// Shadow: coupled distal joints, five fingers, a longer chain (its whole run's mean penetration
// was 6 % off the CPU's on the H100, docs/benchmarks.md).
TEST(CudaSynthesis, EvaluationMatchesCpuWithShadow) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f("shadow", {"thumb", "index", "middle", "ring", "little"});
  expect_evaluation_matches_cpu(f);
}

// In contact (after 150 CPU iterations): the distance and penetration terms are live there.
TEST(CudaSynthesis, EvaluationMatchesCpuInContact) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f;
  expect_evaluation_matches_cpu(f, true);
}

TEST(CudaSynthesis, EvaluationMatchesCpuInContactWithShadow) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f("shadow", {"thumb", "index", "middle", "ring", "little"});
  expect_evaluation_matches_cpu(f, true);
}

TEST(CudaSynthesis, GreedyRunMatchesCpuWithinOnePercent) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f;
  const std::int64_t B = 32;
  const auto make = [&](bool graph) {
    return f.registry.create<Optimizer>(
        nlohmann::json{{"type", "optimizer.greedy_gd"}, {"iterations", 100}, {"cuda_graph", graph}}, "t: optimizer");
  };
  const auto optimizer = make(true);
  ASSERT_TRUE(optimizer->has_cuda());
  std::vector<double> q = f.start(B, 3);
  q.resize(B * f.kinematics->q_size());  // object 0 only
  const std::vector<double> q0 = q;
  SynthesisProblem cpu(*f.kinematics, f.fingers, *f.geometry[0], f.energies, B);
  const OptimizerReport cpu_report = optimizer->minimize(cpu, q.data(), {});

  // The CUDA twin, with the graph and without (the same kernels: the same result), and
  // with progress calls that evaluate in between, as the job does.
  std::vector<std::vector<float>> finals;
  std::vector<OptimizerReport> reports;
  for (const bool graph : {true, false}) {
    CudaSynthesisProblem gpu(*f.kinematics, f.fingers, {{f.geometry[0].get(), f.geometry[0].get(), B}}, f.energies,
                             *f.setup);
    DeviceArray<float> dq, scratch(B);
    dq.upload(as_float(q0));
    int calls = 0;
    reports.push_back(make(graph)->minimize_cuda(gpu, dq.data(), [&](const OptimizerProgress& p) {
      ASSERT_NE(p.device_q, nullptr);
      gpu.evaluate(p.device_q, B, scratch.data(), nullptr);
      EXPECT_EQ(gpu.energy_costs_host().size(), f.energies.size() * B);
      ++calls;
    }));
    EXPECT_EQ(calls, 10);
    finals.push_back(dq.download(q.size()));
  }
  EXPECT_EQ(finals[0], finals[1]) << "graph and direct launches differ";
  const OptimizerReport& gpu_report = reports[0];
  ASSERT_EQ(gpu_report.mean_cost.size(), cpu_report.mean_cost.size());
  EXPECT_NEAR(gpu_report.mean_cost.front(), cpu_report.mean_cost.front(),
              1e-4 * std::abs(cpu_report.mean_cost.front()));
  EXPECT_LT(gpu_report.mean_cost.back(), gpu_report.mean_cost.front());
  EXPECT_LT(cpu_report.mean_cost.back(), cpu_report.mean_cost.front());
  // The final poses evaluated on the CPU (double): mean energy within 1 %.
  std::vector<double> q_gpu(finals[0].begin(), finals[0].end()), cost_cpu(B), cost_gpu(B);
  cpu.evaluate(q.data(), cost_cpu.data(), nullptr, nullptr);
  cpu.evaluate(q_gpu.data(), cost_gpu.data(), nullptr, nullptr);
  const double a = mean_of(cost_cpu), b = mean_of(cost_gpu);
  EXPECT_LT(std::abs(a - b), 0.01 * std::abs(a)) << "CPU " << a << ", CUDA " << b;
}

// Patience: steps so large that no candidate ever helps (monotone keeps every pose), so both
// twins stop after exactly `patience` iterations, though the GPU's host looks only every 10.
TEST(CudaSynthesis, PatienceStopsWhereTheCpuStops) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f;
  const std::int64_t B = 16;
  const auto optimizer = f.registry.create<Optimizer>(
      nlohmann::json{{"type", "optimizer.greedy_gd"}, {"iterations", 60}, {"patience", 7}, {"monotone", true},
                     {"step_translation", 10}, {"step_rotation", 10}, {"step_joints", 10}},
      "t: optimizer");
  std::vector<double> q = f.start(B, 5);
  q.resize(B * f.kinematics->q_size());
  const std::vector<float> q0 = as_float(q);
  SynthesisProblem cpu(*f.kinematics, f.fingers, *f.geometry[0], f.energies, B);
  const OptimizerReport cpu_report = optimizer->minimize(cpu, q.data(), {});
  ASSERT_EQ(cpu_report.iterations, 7) << cpu_report.message;

  CudaSynthesisProblem gpu(*f.kinematics, f.fingers, {{f.geometry[0].get(), f.geometry[0].get(), B}}, f.energies,
                           *f.setup);
  DeviceArray<float> dq;
  dq.upload(q0);
  std::vector<std::int64_t> seen;
  const OptimizerReport gpu_report =
      optimizer->minimize_cuda(gpu, dq.data(), [&](const OptimizerProgress& p) { seen.push_back(p.done); });
  EXPECT_EQ(gpu_report.iterations, 7);
  EXPECT_EQ(gpu_report.termination, Termination::kNoProgress);
  EXPECT_EQ(gpu_report.message, cpu_report.message);
  EXPECT_EQ(gpu_report.mean_cost.size(), 8u);
  EXPECT_EQ(seen, std::vector<std::int64_t>{7});
  EXPECT_EQ(dq.download(q0.size()), q0) << "monotone: no pose moved";
}

// optimizer.annealing's twin on the synthesis problem, at temperature 0 (a pose moves only
// downhill): the first steps' mean costs are the CPU's to float rounding (the same steps and
// decisions); every pose ends no higher than it started. The runs then part where a step
// nearly ties: the steps are normalized by the running mean and do not shrink near a minimum,
// so a pose that takes another step in float goes on elsewhere (on an H100 the final mean
// energy was 11 % above the CPU's, 2026-12-22); the final means stay within 25 %. With
// progress calls that evaluate in between, as the job does.
TEST(CudaSynthesis, AnnealingRunLowersEveryPoseAsTheCpu) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  TwoObjects f;
  const std::int64_t B = 32;
  const auto optimizer = f.registry.create<Optimizer>(
      nlohmann::json{{"type", "optimizer.annealing"}, {"iterations", 100}, {"temperature", 0}}, "t: optimizer");
  ASSERT_TRUE(optimizer->has_cuda());
  std::vector<double> q = f.start(B, 3);
  q.resize(B * f.kinematics->q_size());  // object 0 only
  const std::vector<double> q0 = q;
  SynthesisProblem cpu(*f.kinematics, f.fingers, *f.geometry[0], f.energies, B);
  const OptimizerReport cpu_report = optimizer->minimize(cpu, q.data(), {});

  CudaSynthesisProblem gpu(*f.kinematics, f.fingers, {{f.geometry[0].get(), f.geometry[0].get(), B}}, f.energies,
                           *f.setup);
  EXPECT_EQ(gpu.resampling(), nullptr) << "these energies have no random state";
  DeviceArray<float> dq, scratch(B);
  dq.upload(as_float(q0));
  int calls = 0;
  const OptimizerReport gpu_report = optimizer->minimize_cuda(gpu, dq.data(), [&](const OptimizerProgress& p) {
    ASSERT_NE(p.device_q, nullptr);
    gpu.evaluate(p.device_q, B, scratch.data(), nullptr);
    ++calls;
  });
  EXPECT_EQ(calls, 10);
  EXPECT_EQ(gpu_report.evaluations, 101 * B);
  EXPECT_EQ(gpu_report.calls, 101);
  ASSERT_EQ(gpu_report.mean_cost.size(), cpu_report.mean_cost.size());
  for (std::size_t t = 0; t < 4; ++t)
    EXPECT_NEAR(gpu_report.mean_cost[t], cpu_report.mean_cost[t], 1e-3 * std::abs(cpu_report.mean_cost[t]))
        << "step " << t;
  for (std::size_t t = 1; t < gpu_report.mean_cost.size(); ++t)
    EXPECT_LE(gpu_report.mean_cost[t], gpu_report.mean_cost[t - 1]) << t;
  EXPECT_LT(gpu_report.mean_cost.back(), gpu_report.mean_cost.front());
  const std::vector<float> final_gpu = dq.download(q.size());
  std::vector<double> q_gpu(final_gpu.begin(), final_gpu.end()), cost_start(B), cost_cpu(B), cost_gpu(B);
  cpu.evaluate(q0.data(), cost_start.data(), nullptr, nullptr);
  cpu.evaluate(q.data(), cost_cpu.data(), nullptr, nullptr);
  cpu.evaluate(q_gpu.data(), cost_gpu.data(), nullptr, nullptr);
  for (std::int64_t b = 0; b < B; ++b)
    EXPECT_LE(cost_gpu[b], cost_start[b] + 1e-3 * std::abs(cost_start[b])) << "pose " << b;
  const double a = mean_of(cost_cpu), b = mean_of(cost_gpu);
  std::string trajectories;
  for (std::size_t t = 0; t < cpu_report.mean_cost.size(); t += 10)
    trajectories += " " + std::to_string(t) + ": " + std::to_string(cpu_report.mean_cost[t]) + " / " +
                    std::to_string(gpu_report.mean_cost[t]);
  EXPECT_LT(std::abs(a - b), 0.25 * std::abs(a)) << "CPU " << a << ", CUDA " << b << "; mean cost, CPU / CUDA:"
                                                 << trajectories;
  std::printf("annealing mean cost by step, CPU / CUDA:%s; final CPU %.6g, CUDA %.6g\n", trajectories.c_str(), a, b);
}

// With several groups the energies' prepare_cuda sees them (SynthesisSetup::objects: mesh,
// contact geometry and poses of each, in the batch's order); with one, the caller's setup as is.
TEST(CudaSynthesis, EnergiesSeeTheLaunchsObjects) {
  SKIP_WITHOUT_CUDA();
  if (!have_plugins()) GTEST_SKIP() << "needs geometry.bvh and hand.urdf";
  // An energy that records the setup of its prepare_cuda and costs nothing.
  struct Recorder final : Energy {
    std::vector<SynthesisSetup::LaunchObject> objects;
    std::vector<std::int32_t> pose_objects;
    void prepare(const SynthesisSetup&) override {}
    void evaluate(const PoseBatch&, double*, PoseBatchGradient*) const override {}
    bool prepare_cuda(const SynthesisSetup& setup, std::int64_t) override {
      objects = setup.objects;
      pose_objects = setup.pose_objects();
      return true;
    }
    void evaluate_cuda(const DevicePoseBatch&, float*, DevicePoseBatchGradient*, void*) const override {}
  };
  TwoObjects f;
  std::vector<WeightedEnergy> energies;
  energies.push_back({"recorder", 1.0, std::make_unique<Recorder>()});
  const auto& recorder = static_cast<const Recorder&>(*energies[0].energy);
  std::vector<ObjectGroup> groups = f.groups(3);
  groups[1].count = 2;
  for (std::size_t o = 0; o < 2; ++o) groups[o].mesh = &f.meshes[o];
  CudaSynthesisProblem two(*f.kinematics, f.fingers, groups, energies, *f.setup);
  two.reserve(5);
  ASSERT_EQ(recorder.objects.size(), 2u);
  for (std::size_t o = 0; o < 2; ++o) {
    EXPECT_EQ(recorder.objects[o].mesh, &f.meshes[o]);
    EXPECT_EQ(recorder.objects[o].geometry, f.geometry[o].get());
    EXPECT_EQ(recorder.objects[o].poses, groups[o].count);
  }
  EXPECT_EQ(recorder.pose_objects, (std::vector<std::int32_t>{0, 0, 0, 1, 1}));
  CudaSynthesisProblem one(*f.kinematics, f.fingers, {groups[0]}, energies, *f.setup);
  one.reserve(3);
  EXPECT_TRUE(recorder.objects.empty());
}

}  // namespace
}  // namespace dexwrench
