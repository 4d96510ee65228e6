// optimizer.annealing: DexGraspNet's schedule and Metropolis test, on the shared test
// problems and on a problem with a random state of its own; the CUDA twin against the CPU
// (skipped without a device).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "../greedy_gd/optimizer_test_problems.h"
#include "annealing.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/random.h"
#include "metropolis_draw.h"

namespace dexwrench {
namespace {

TEST(Annealing, AtZeroTemperatureNoPoseEverRises) {
  AnnealingOptions o;
  o.iterations = 300;
  o.temperature = 0;
  o.step_size = 0.05;
  testing::PoseAlignment problem(6, 2, 4);
  std::vector<double> q = problem.start;
  // A problem that records each pose's accepted cost through evaluate's results.
  const OptimizerReport report = Annealing(o).minimize(problem, q.data(), {});
  ASSERT_EQ(report.mean_cost.size(), 301u);
  for (std::size_t t = 1; t < report.mean_cost.size(); ++t) EXPECT_LE(report.mean_cost[t], report.mean_cost[t - 1] + 1e-15);
  EXPECT_LT(report.final_cost(), 0.5 * report.initial_cost());
  EXPECT_EQ(report.evaluations, 301 * 6);
  EXPECT_EQ(report.poses_by_termination[static_cast<int>(Termination::kIterationLimit)], 6);
}

// One coordinate x with cost (x - 1)^2 + state, where the state is a per-pose integer in
// [0, 9] that the problem proposes at random: the optimizer must settle it with the pose.
class DiscreteStateProblem final : public BatchProblem, public Resampling {
 public:
  explicit DiscreteStateProblem(std::int64_t batch) : state_(batch, 9), previous_(batch, 9) {}
  std::int64_t batch() const override { return static_cast<std::int64_t>(state_.size()); }
  int ambient_dim() const override { return 1; }
  int tangent_dim() const override { return 1; }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    for (std::int64_t b = 0; b < batch(); ++b) {
      if (active && !active[b]) continue;
      cost[b] = (q[b] - 1) * (q[b] - 1) + state_[b];
      if (grad) grad[b] = 2 * (q[b] - 1);
    }
  }
  void retract(const double* q, const double* delta, double* out, std::int64_t count) const override {
    for (std::int64_t b = 0; b < count; ++b) out[b] = q[b] + delta[b];
  }
  Resampling* resampling() override { return this; }
  void propose(std::uint64_t seed, std::int64_t batch) override {
    ++proposals;
    previous_ = state_;
    for (std::int64_t b = 0; b < batch; ++b) state_[b] = static_cast<int>(mix_seed(seed, b) % 10);
  }
  void settle(const unsigned char* keep, std::int64_t batch) override {
    for (std::int64_t b = 0; b < batch; ++b)
      if (!keep[b]) state_[b] = previous_[b];
  }
  std::vector<int> state_, previous_;
  int proposals = 0;
};

TEST(Annealing, SettlesTheProblemsRandomStateWithThePose) {
  DiscreteStateProblem problem(16);
  std::vector<double> q(16, 0.5);
  AnnealingOptions o;
  o.iterations = 2000;
  const OptimizerReport report = Annealing(o).minimize(problem, q.data(), {});
  EXPECT_EQ(problem.proposals, 2000);
  // The cost the optimizer ends with is the cost of the final pose with the final state.
  std::vector<double> cost(16);
  problem.evaluate(q.data(), cost.data(), nullptr, nullptr);
  double mean = 0;
  for (std::int64_t b = 0; b < 16; ++b) mean += cost[b] / 16;
  EXPECT_NEAR(mean, report.final_cost(), 1e-12);
  // Cooled to a temperature of 18 x 0.95^66 = 0.6, most poses end in state 0 near x = 1.
  int at_zero = 0;
  for (std::int64_t b = 0; b < 16; ++b) {
    at_zero += problem.state_[b] == 0;
    EXPECT_NEAR(q[b], 1.0, 0.05);
  }
  EXPECT_GE(at_zero, 8);
}

TEST(Annealing, StepsFollowTheRmsPropRuleWithTheBatchSharedMean) {
  // Cost x^2 per pose: the first step is -s g / (sqrt(mu mean(g^2)) + eps) for every pose.
  DiscreteStateProblem problem(2);
  std::vector<double> q = {2.0, 3.0};  // gradients 2, 4 (of (x - 1)^2)
  AnnealingOptions o;
  o.iterations = 1;
  o.temperature = 1e9;  // accept anything
  Annealing(o).minimize(problem, q.data(), {});
  const double ema = 0.98 * (4.0 + 16.0) / 2;
  EXPECT_NEAR(q[0], 2.0 - 0.005 * 2 / (std::sqrt(ema) + 1e-6), 1e-12);
  EXPECT_NEAR(q[1], 3.0 - 0.005 * 4 / (std::sqrt(ema) + 1e-6), 1e-12);
}

// ---- the Metropolis draws ------------------------------------------------------------

TEST(MetropolisDraw, IsRngsFirstUniformBitForBit) {
  // The draw that both paths use is the one the CPU path took from Rng before.
  Rng seeds(12345);
  for (int i = 0; i < 2000; ++i) {
    const std::uint64_t seed = i < 4 ? static_cast<std::uint64_t>(i) : seeds.bits();
    std::mt19937_64 engine(seed);
    ASSERT_EQ(mt19937_64_first(seed), engine()) << seed;
  }
  for (std::uint64_t seed : {0ull, 7ull, 123456789ull})
    for (std::int64_t t = 0; t < 40; t += 3)
      for (std::int64_t b = 0; b < 50; b += 7) {
        Rng rng(mix_seed(mix_seed(seed ^ 0xA5A5A5A5ull, static_cast<std::uint64_t>(t)), static_cast<std::uint64_t>(b)));
        ASSERT_EQ(metropolis_uniform(seed, t, b), rng.uniform()) << seed << " " << t << " " << b;
      }
}

TEST(MetropolisDraw, AcceptsDownhillAlwaysUphillByChanceAndNeverANonFiniteCost) {
  EXPECT_TRUE(metropolis_accepts(2.0, 1.0, 0.0, 0.99));
  EXPECT_TRUE(metropolis_accepts(2.0, 2.0, 0.0, 0.99));
  EXPECT_FALSE(metropolis_accepts(1.0, 2.0, 0.0, 0.0));
  EXPECT_TRUE(metropolis_accepts(1.0, 2.0, 1.0, 0.36));   // exp(-1) = 0.368
  EXPECT_FALSE(metropolis_accepts(1.0, 2.0, 1.0, 0.37));
  EXPECT_FALSE(metropolis_accepts(1.0, std::nan(""), 1e9, 0.0));
  EXPECT_FALSE(metropolis_accepts(1.0, INFINITY, 1e9, 0.0));
}

// ---- the CUDA twin -------------------------------------------------------------------

TEST(AnnealingCuda, HasACudaPathExactlyWhenBuiltWithCuda) {
  const Annealing annealing{AnnealingOptions{}};
#ifdef DEXWRENCH_WITH_CUDA
  EXPECT_TRUE(annealing.has_cuda());
#else
  EXPECT_FALSE(annealing.has_cuda());
#endif
}

// A device problem whose tangent groups do not tile its tangent space: refused before any
// device work, so this runs without a GPU.
class BadGroupsDeviceProblem final : public DeviceBatchProblem {
 public:
  std::int64_t batch() const override { return 2; }
  int ambient_dim() const override { return 4; }
  int tangent_dim() const override { return 4; }
  std::vector<TangentGroup> tangent_groups() const override { return {{TangentKind::kTranslation, 3}}; }
  void* stream() const override { return nullptr; }
  void reserve(std::int64_t) override { ADD_FAILURE() << "reserve called"; }
  void evaluate(const float*, std::int64_t, float*, float*) override { ADD_FAILURE() << "evaluate called"; }
  void retract(const float*, const float*, float*, std::int64_t) override { ADD_FAILURE() << "retract called"; }
};

TEST(AnnealingCuda, RefusesTangentGroupsThatDoNotTileBeforeTouchingTheDevice) {
  BadGroupsDeviceProblem problem;
  EXPECT_THAT([&] { Annealing(AnnealingOptions{}).minimize_cuda(problem, nullptr, {}); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("tangent groups sum to 3, its tangent dim is 4")));
}

// A DeviceBatchProblem that evaluates a CPU problem: it downloads the float32 poses,
// evaluates (or retracts) them in double on the host and uploads float32 results. The device
// buffers, kernels and copies of minimize_cuda are the real ones; only the evaluation runs on
// the host, so the GPU path can be compared with the CPU on the CPU's own test problems. It
// synchronizes inside evaluate (blocking copies), which the interface allows only for
// optimizers that capture no CUDA graph, as minimize_annealing_cuda.
class HostBackedDeviceProblem final : public DeviceBatchProblem {
 public:
  explicit HostBackedDeviceProblem(BatchProblem& cpu) : cpu_(cpu) {}
  std::int64_t batch() const override { return cpu_.batch(); }
  int ambient_dim() const override { return cpu_.ambient_dim(); }
  int tangent_dim() const override { return cpu_.tangent_dim(); }
  std::vector<TangentGroup> tangent_groups() const override { return cpu_.tangent_groups(); }
  void* stream() const override { return stream_.get(); }
  void reserve(std::int64_t rows) override { EXPECT_EQ(rows, batch()); }
  void evaluate(const float* q, std::int64_t N, float* cost, float* grad) override {
    EXPECT_EQ(N, batch());
    const std::vector<double> x = download(q, N * ambient_dim());
    std::vector<double> c(N), g(N * tangent_dim());
    cpu_.evaluate(x.data(), c.data(), grad ? g.data() : nullptr, nullptr);
    upload(c, cost);
    if (grad) upload(g, grad);
  }
  void retract(const float* q, const float* delta, float* q_out, std::int64_t N) override {
    const std::vector<double> x = download(q, N * ambient_dim()), d = download(delta, N * tangent_dim());
    std::vector<double> out(N * ambient_dim());
    cpu_.retract(x.data(), d.data(), out.data(), N);
    upload(out, q_out);
  }
  Resampling* resampling() override { return cpu_.resampling(); }

  // Host <-> device in float32 (plain copies on the legacy stream wait for stream_'s work).
  static std::vector<double> download(const float* device, std::int64_t n) {
    std::vector<float> f(n);
    device_download(f.data(), device, n * sizeof(float));
    return std::vector<double>(f.begin(), f.end());
  }
  static void upload(const std::vector<double>& host, float* device) {
    const std::vector<float> f(host.begin(), host.end());
    device_upload(device, f.data(), f.size() * sizeof(float));
  }

 private:
  BatchProblem& cpu_;
  DeviceStream stream_;
};

// Forwards to a problem and logs what an optimizer asks of it: evaluations, retractions,
// and its Resampling's proposals (seeds) and settlements (masks).
class RecordingProblem final : public BatchProblem, public Resampling {
 public:
  explicit RecordingProblem(BatchProblem& inner) : inner_(inner) {}
  std::int64_t batch() const override { return inner_.batch(); }
  int ambient_dim() const override { return inner_.ambient_dim(); }
  int tangent_dim() const override { return inner_.tangent_dim(); }
  std::vector<TangentGroup> tangent_groups() const override { return inner_.tangent_groups(); }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    log.push_back(grad ? "evaluate+grad" : "evaluate");
    inner_.evaluate(q, cost, grad, active);
  }
  void retract(const double* q, const double* delta, double* q_out, std::int64_t count) const override {
    log.push_back("retract");
    inner_.retract(q, delta, q_out, count);
  }
  Resampling* resampling() override { return inner_.resampling() ? this : nullptr; }
  void propose(std::uint64_t seed, std::int64_t batch) override {
    log.push_back("propose " + std::to_string(seed) + " " + std::to_string(batch));
    inner_.resampling()->propose(seed, batch);
  }
  void settle(const unsigned char* keep, std::int64_t batch) override {
    std::string mask;
    for (std::int64_t b = 0; b < batch; ++b) mask += keep[b] ? '1' : '0';
    log.push_back("settle " + mask);
    inner_.resampling()->settle(keep, batch);
  }
  mutable std::vector<std::string> log;

 private:
  BatchProblem& inner_;
};

// Rounds what passes between the optimizer and a problem to float32, as on the device:
// the CPU path on it shows what float storage alone does to a run (no GPU needed).
class FloatRoundedProblem final : public BatchProblem {
 public:
  explicit FloatRoundedProblem(BatchProblem& inner) : inner_(inner) {}
  std::int64_t batch() const override { return inner_.batch(); }
  int ambient_dim() const override { return inner_.ambient_dim(); }
  int tangent_dim() const override { return inner_.tangent_dim(); }
  std::vector<TangentGroup> tangent_groups() const override { return inner_.tangent_groups(); }
  Resampling* resampling() override { return inner_.resampling(); }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    const std::vector<double> x = rounded(q, batch() * ambient_dim());
    inner_.evaluate(x.data(), cost, grad, active);
    round(cost, batch());
    if (grad) round(grad, batch() * tangent_dim());
  }
  void retract(const double* q, const double* delta, double* q_out, std::int64_t count) const override {
    const std::vector<double> x = rounded(q, count * ambient_dim()), d = rounded(delta, count * tangent_dim());
    inner_.retract(x.data(), d.data(), q_out, count);
    round(q_out, count * ambient_dim());
  }

 private:
  static std::vector<double> rounded(const double* x, std::int64_t n) {
    std::vector<double> out(x, x + n);
    round(out.data(), n);
    return out;
  }
  static void round(double* x, std::int64_t n) {
    for (std::int64_t i = 0; i < n; ++i) x[i] = static_cast<float>(x[i]);
  }
  BatchProblem& inner_;
};

TEST(AnnealingCuda, FloatStorageAloneStaysWithinTheGpuTestsTolerances) {
  // The GPU tests below compare float32 runs with the CPU's double runs within 1e-4; the
  // CPU path on float-rounded evaluations shows that the tolerance allows for float storage.
  for (const double temperature : {1e9, 0.0}) {
    AnnealingOptions o;
    o.iterations = 300;
    o.temperature = temperature;
    o.step_size = temperature > 0 ? 0.02 : 0.05;
    testing::PoseAlignment problem(6, 2, 4);
    FloatRoundedProblem rounded(problem);
    std::vector<double> q = problem.start, qf = problem.start;
    const OptimizerReport exact = Annealing(o).minimize(problem, q.data(), {});
    const OptimizerReport in_float = Annealing(o).minimize(rounded, qf.data(), {});
    if (temperature > 0)
      for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(qf[i], q[i], 1e-4) << i;
    else
      EXPECT_NEAR(in_float.final_cost(), exact.final_cost(), 1e-3 * exact.initial_cost());
  }
  AnnealingOptions o;
  o.iterations = 300;
  o.seed = 17;
  DiscreteStateProblem exact_problem(16), float_problem(16);
  RecordingProblem exact_log(exact_problem), float_log(float_problem);
  FloatRoundedProblem rounded(float_log);
  std::vector<double> q(16, 0.5), qf(16, 0.5);
  Annealing(o).minimize(exact_log, q.data(), {});
  Annealing(o).minimize(rounded, qf.data(), {});
  EXPECT_EQ(float_log.log, exact_log.log);
  for (int b = 0; b < 16; ++b) EXPECT_NEAR(qf[b], q[b], 1e-4) << b;
}

// Runs minimize_cuda on `cpu` through the host-backed device problem, from `start`.
OptimizerReport minimize_on_device(const Annealing& annealing, BatchProblem& cpu, std::vector<double>& q,
                                   std::vector<OptimizerProgress>* seen = nullptr) {
  HostBackedDeviceProblem device(cpu);
  DeviceArray<float> dq(q.size());
  HostBackedDeviceProblem::upload(q, dq.data());
  const OptimizerReport report = annealing.minimize_cuda(device, dq.data(), [&](const OptimizerProgress& p) {
    EXPECT_EQ(p.q, nullptr);
    EXPECT_EQ(p.device_q, dq.data());
    if (seen) seen->push_back(p);
  });
  q = HostBackedDeviceProblem::download(dq.data(), static_cast<std::int64_t>(q.size()));
  return report;
}

#define SKIP_WITHOUT_CUDA() \
  if (!cuda_available()) GTEST_SKIP() << "no CUDA device: " << cuda_device_description()

TEST(AnnealingCuda, FollowsTheCpuStepsOnPoseAlignment) {
  SKIP_WITHOUT_CUDA();
  // Every proposal accepted: the trajectory is the RMSProp-like steps alone.
  AnnealingOptions o;
  o.iterations = 300;
  o.temperature = 1e9;
  o.step_size = 0.02;
  testing::PoseAlignment problem(6, 2, 4);
  std::vector<double> cpu_q = problem.start, gpu_q = problem.start;
  const OptimizerReport cpu = Annealing(o).minimize(problem, cpu_q.data(), {});
  const OptimizerReport gpu = minimize_on_device(Annealing(o), problem, gpu_q);
  for (std::size_t i = 0; i < cpu_q.size(); ++i) EXPECT_NEAR(gpu_q[i], cpu_q[i], 1e-4) << i;
  ASSERT_EQ(gpu.mean_cost.size(), cpu.mean_cost.size());
  for (std::size_t t = 0; t < cpu.mean_cost.size(); ++t)
    EXPECT_NEAR(gpu.mean_cost[t], cpu.mean_cost[t], 1e-4 * cpu.mean_cost[0]) << t;
  EXPECT_EQ(gpu.message, cpu.message);
  EXPECT_EQ(gpu.evaluations, cpu.evaluations);
  EXPECT_EQ(gpu.calls, cpu.calls);
  EXPECT_EQ(gpu.iterations, 300);
}

TEST(AnnealingCuda, AtZeroTemperatureLowersEveryPoseAsTheCpu) {
  SKIP_WITHOUT_CUDA();
  AnnealingOptions o;
  o.iterations = 300;
  o.temperature = 0;
  o.step_size = 0.05;
  testing::PoseAlignment problem(6, 2, 4);
  std::vector<double> cpu_q = problem.start, gpu_q = problem.start;
  const OptimizerReport cpu = Annealing(o).minimize(problem, cpu_q.data(), {});
  std::vector<OptimizerProgress> seen;
  const OptimizerReport gpu = minimize_on_device(Annealing(o), problem, gpu_q, &seen);
  std::vector<double> start_cost(6), end_cost(6);
  problem.evaluate(problem.start.data(), start_cost.data(), nullptr, nullptr);
  problem.evaluate(gpu_q.data(), end_cost.data(), nullptr, nullptr);
  for (int b = 0; b < 6; ++b) EXPECT_LT(end_cost[b], start_cost[b]) << b;
  for (std::size_t t = 1; t < gpu.mean_cost.size(); ++t) EXPECT_LE(gpu.mean_cost[t], gpu.mean_cost[t - 1] + 1e-6);
  EXPECT_LT(gpu.final_cost(), 0.5 * gpu.initial_cost());
  // Near the minimum float and double may decide a tie differently: the costs agree loosely.
  EXPECT_NEAR(gpu.final_cost(), cpu.final_cost(), 1e-3 * cpu.initial_cost());
  EXPECT_EQ(gpu.evaluations, 301 * 6);
  EXPECT_EQ(gpu.calls, 301);
  EXPECT_EQ(gpu.poses_by_termination[static_cast<int>(Termination::kIterationLimit)], 6);
  ASSERT_EQ(seen.size(), 30u);  // every 10 steps
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].done, static_cast<std::int64_t>(10 * (i + 1)));
    EXPECT_EQ(seen[i].total, 300);
    EXPECT_EQ(seen[i].mean_cost, gpu.mean_cost[10 * (i + 1)]);
  }
}

TEST(AnnealingCuda, ProposesAndSettlesAsTheCpuWithTheSameSeedsAndMasks) {
  SKIP_WITHOUT_CUDA();
  AnnealingOptions o;
  o.iterations = 300;
  o.seed = 17;
  DiscreteStateProblem cpu_inner(16), gpu_inner(16);
  RecordingProblem cpu_problem(cpu_inner), gpu_problem(gpu_inner);
  std::vector<double> cpu_q(16, 0.5), gpu_q(16, 0.5);
  const OptimizerReport cpu = Annealing(o).minimize(cpu_problem, cpu_q.data(), {});
  const OptimizerReport gpu = minimize_on_device(Annealing(o), gpu_problem, gpu_q);
  // evaluate+grad, then per step: retract, propose, evaluate+grad, settle; all equal.
  ASSERT_EQ(gpu_problem.log.size(), 1u + 4u * 300u);
  EXPECT_EQ(gpu_problem.log, cpu_problem.log);
  EXPECT_EQ(gpu_inner.state_, cpu_inner.state_);
  for (int b = 0; b < 16; ++b) EXPECT_NEAR(gpu_q[b], cpu_q[b], 1e-4) << b;
  EXPECT_EQ(gpu.message, cpu.message);
  EXPECT_NEAR(gpu.final_cost(), cpu.final_cost(), 1e-4);
  // The masks mix acceptances and rejections (the test would not notice a constant mask).
  int rejected = 0;
  for (const std::string& entry : gpu_problem.log)
    if (entry.rfind("settle", 0) == 0) rejected += static_cast<int>(std::count(entry.begin(), entry.end(), '0'));
  EXPECT_GT(rejected, 100);
  EXPECT_LT(rejected, 300 * 16 - 100);
}

}  // namespace
}  // namespace dexwrench
