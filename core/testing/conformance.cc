// The testing kit's conformance checks: what every plugin of a kind must do.
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dexwrench/contact_model.h"
#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/optimizer.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "dexwrench/testing.h"

namespace dexwrench::testing {

double relative_difference(const std::vector<float>& a, const std::vector<double>& b) {
  double worst = 0, largest = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(a[i]) - b[i]));
    largest = std::max(largest, std::abs(b[i]));
  }
  return std::isfinite(worst) ? worst / std::max(largest, 1e-12) : INFINITY;
}

namespace {

bool all_finite(const std::vector<double>& xs) {
  for (const double x : xs)
    if (!std::isfinite(x)) return false;
  return true;
}

// Blocks the plugin must refuse, each with the JSON path its message must name: an
// unknown key, then per declared key a wrong type and values out of its range or choices.
std::vector<std::pair<nlohmann::json, std::string>> bad_blocks(const PluginInfo& info, const nlohmann::json& block,
                                                                const std::string& where) {
  std::vector<std::pair<nlohmann::json, std::string>> bad;
  nlohmann::json unknown = block;
  unknown["no_such_key"] = 1;
  bad.push_back({unknown, where + ".no_such_key: unknown key"});
  for (const ConfigKey& key : info.keys) {
    const std::string at = where + "." + key.name;
    const auto with = [&](nlohmann::json value) {
      nlohmann::json b = block;
      b[key.name] = std::move(value);
      bad.push_back({b, at + ": expected"});
    };
    switch (key.type) {
      case KeyType::kBool: with("yes"); break;
      case KeyType::kInt:
      case KeyType::kNumber:
        with("one");
        if (std::isfinite(key.min)) with(key.min - 1);
        if (std::isfinite(key.max)) with(key.max + 1);
        break;
      case KeyType::kString:
        with(3);
        if (!key.choices.empty()) with("no-such-choice");
        break;
      case KeyType::kNumbers:
        with("one");
        if (key.length > 0) with(std::vector<double>(key.length + 1, 0.0));
        break;
      case KeyType::kObject: with(3); break;
      case KeyType::kJson: break;  // anything goes
    }
  }
  return bad;
}

// Builds `block` and checks the refusals; the built plugin, or null after a failure.
template <class Interface>
std::unique_ptr<Interface> build_checked(const Registry& registry, const nlohmann::json& block,
                                         const ConformanceOptions& options, Conformance& result) {
  const std::string where = "conformance.json: plugin";
  std::unique_ptr<Interface> built;
  try {
    built = registry.create<Interface>(block, where);
  } catch (const std::exception& e) {
    result.failures.push_back(std::string("does not build from ") + block.dump() + ": " + e.what());
    return nullptr;
  }
  const PluginInfo* info = registry.find(block.at("type").get<std::string>());
  std::vector<std::pair<nlohmann::json, std::string>> bad = bad_blocks(*info, block, where);
  for (const auto& [text, expected] : options.bad_configs) bad.push_back({nlohmann::json::parse(text), expected});
  for (const auto& [b, expected] : bad) {
    try {
      registry.create<Interface>(b, where);
      result.failures.push_back("accepts the bad config " + b.dump() + " (expected a message with '" + expected + "')");
    } catch (const Error& e) {
      if (std::string(e.what()).find(expected) == std::string::npos)
        result.failures.push_back("refuses " + b.dump() + " with '" + e.what() + "', which does not name '" + expected + "'");
    } catch (const std::exception& e) {
      result.failures.push_back("refuses " + b.dump() + " with an internal error, not a dexwrench::Error: " + e.what());
    }
  }
  return built;
}

void check_gradient_into(const GradientCheck& check, const ConformanceOptions& options, const std::string& what,
                         Conformance& result) {
  if (!(check.max_rel_error <= options.gradient_tolerance))
    result.failures.push_back(what + ": the gradient does not match central differences: " + check.describe());
}

std::vector<float> to_float(const double* x, std::size_t n) { return std::vector<float>(x, x + n); }
std::vector<double> to_double(const std::vector<float>& x) { return std::vector<double>(x.begin(), x.end()); }

// The energy's evaluate_cuda against its evaluate at the same (float-rounded) inputs: costs
// and every partial buffer to `tolerance` of the buffer's largest magnitude.
void compare_energy_cuda(Energy& energy, const EnergyCase& c, const std::vector<double>& q, double tolerance,
                         Conformance& result) {
  const PoseBatch poses = c.batch(q);
  const std::int64_t B = poses.batch;
  const int m = poses.contacts, S = poses.spheres, T = poses.tangent, D = c.kinematics().q_size();
  // Inputs rounded to float, so that both backends see the same numbers.
  const std::vector<float> fq = to_float(q.data(), B * D), fx = to_float(poses.contact_points, 3 * m * B),
                           fp = to_float(poses.surface_points, 3 * m * B), fn = to_float(poses.surface_normals, 3 * m * B),
                           fd = to_float(poses.contact_distance, m * B), fc = to_float(poses.sphere_centres, 3 * S * B),
                           fr = to_float(poses.sphere_radii, S), fsd = to_float(poses.sphere_distance, S * B);
  const std::vector<double> dq = to_double(fq), dx = to_double(fx), dp = to_double(fp), dn = to_double(fn),
                            dd = to_double(fd), dc = to_double(fc), dr = to_double(fr), dsd = to_double(fsd);
  PoseBatch rounded = poses;
  rounded.q = dq.data(), rounded.contact_points = dx.data(), rounded.surface_points = dp.data();
  rounded.surface_normals = dn.data(), rounded.contact_distance = dd.data(), rounded.sphere_centres = dc.data();
  rounded.sphere_radii = dr.data(), rounded.sphere_distance = dsd.data();
  const std::size_t sizes[7] = {static_cast<std::size_t>(3 * m * B), static_cast<std::size_t>(3 * m * B),
                                static_cast<std::size_t>(3 * m * B), static_cast<std::size_t>(m * B),
                                static_cast<std::size_t>(3 * S * B), static_cast<std::size_t>(S * B),
                                static_cast<std::size_t>(T * B)};
  std::vector<double> cpu[7], cpu_cost(B);
  for (int k = 0; k < 7; ++k) cpu[k].assign(sizes[k], 0.0);
  PoseBatchGradient cpu_view{cpu[0].data(), cpu[1].data(), cpu[2].data(), cpu[3].data(),
                             cpu[4].data(), cpu[5].data(), cpu[6].data()};
  energy.evaluate(rounded, cpu_cost.data(), &cpu_view);

  DeviceStream stream;
  DeviceArray<float> gq, gx, gp, gn, gd, gc, gr, gsd, cost(B), buffers[7];
  gq.upload(fq), gx.upload(fx), gp.upload(fp), gn.upload(fn), gd.upload(fd), gc.upload(fc), gr.upload(fr), gsd.upload(fsd);
  for (int k = 0; k < 7; ++k) {
    buffers[k].upload(std::vector<float>(sizes[k], 0.0f));
  }
  DevicePoseBatch device{B, m, S, T, D, gq.data(), gx.data(), gp.data(), gn.data(), gd.data(), gc.data(), gr.data(), gsd.data()};
  DevicePoseBatchGradient gradient{buffers[0].data(), buffers[1].data(), buffers[2].data(), buffers[3].data(),
                                   buffers[4].data(), buffers[5].data(), buffers[6].data()};
  energy.evaluate_cuda(device, cost.data(), &gradient, stream.get());
  stream.synchronize();
  const char* names[7] = {"contact_points", "surface_points", "surface_normals", "contact_distance",
                          "sphere_centres", "sphere_distance", "tangent"};
  const double cost_error = relative_difference(cost.download(B), cpu_cost);
  if (!(cost_error <= tolerance))
    result.failures.push_back("CUDA: costs differ from the CPU's by " + std::to_string(cost_error) + " (relative)");
  for (int k = 0; k < 7; ++k) {
    const double error = relative_difference(buffers[k].download(sizes[k]), cpu[k]);
    if (!(error <= tolerance))
      result.failures.push_back(std::string("CUDA: gradient buffer ") + names[k] + " differs from the CPU's by " +
                                std::to_string(error) + " (relative)");
  }
  result.notes.push_back("CUDA: evaluate_cuda compared with evaluate on " + std::to_string(B) + " poses");
}

}  // namespace

std::string Conformance::report() const {
  std::string text;
  for (const std::string& f : failures) text += "FAIL: " + f + "\n";
  for (const std::string& n : notes) text += "note: " + n + "\n";
  return text.empty() ? "conforms\n" : text;
}

// ---- energies ---------------------------------------------------------------------------

Conformance check_energy(const Registry& registry, const nlohmann::json& block, const ConformanceOptions& options,
                         const EnergyCaseOptions& setting) {
  Conformance result;
  std::unique_ptr<Energy> energy = build_checked<Energy>(registry, block, options, result);
  if (!energy) return result;
  const EnergyCase c(registry, test_hand(), setting);
  try {
    energy->prepare(c.setup());
  } catch (const std::exception& e) {
    result.failures.push_back(std::string("prepare fails on the kit's setting: ") + e.what());
    return result;
  }
  const std::int64_t B = options.batch;
  const int T = c.kinematics().tangent_size();
  const std::vector<double> q = c.poses(B, options.seed);

  // Finite outputs; the same cost with and without the gradient.
  std::vector<double> cost, cost_only, grad;
  c.evaluate(*energy, q, cost, &grad);
  c.evaluate(*energy, q, cost_only);
  if (!all_finite(cost)) result.failures.push_back("a cost is not finite");
  if (!all_finite(grad)) result.failures.push_back("a gradient entry is not finite");
  if (cost != cost_only) result.failures.push_back("the cost differs with and without the gradient");
  bool any_cost = false;
  for (const double x : cost) any_cost = any_cost || x != 0;
  if (!any_cost) result.notes.push_back("the cost is 0 at every pose of the kit's setting: the gradient checks saw a constant");

  // Only active poses are written.
  {
    const PoseBatch all = c.batch(q);
    std::vector<unsigned char> active(B, 1);
    active[0] = 0;
    PoseBatch some = all;
    some.active = active.data();
    std::vector<double> marked(B, -12345.0);
    energy->evaluate(some, marked.data(), nullptr);
    if (marked[0] != -12345.0) result.failures.push_back("writes the cost of an inactive pose");
    for (std::int64_t b = 1; b < B; ++b)
      if (marked[b] != cost[b]) {
        result.failures.push_back("an active pose's cost changes when another pose is inactive");
        break;
      }
  }

  // Partials are added into the buffers, never assigned: from buffers holding 1 the result is
  // 1 + what zeroed buffers get.
  {
    const PoseBatch all = c.batch(q);
    const int m = all.contacts, S = all.spheres;
    const std::size_t sizes[7] = {static_cast<std::size_t>(3 * m * B), static_cast<std::size_t>(3 * m * B),
                                  static_cast<std::size_t>(3 * m * B), static_cast<std::size_t>(m * B),
                                  static_cast<std::size_t>(3 * S * B), static_cast<std::size_t>(S * B),
                                  static_cast<std::size_t>(T * B)};
    std::vector<double> zero[7], one[7], scratch(B);
    for (int k = 0; k < 7; ++k) zero[k].assign(sizes[k], 0.0), one[k].assign(sizes[k], 1.0);
    PoseBatchGradient from_zero{zero[0].data(), zero[1].data(), zero[2].data(), zero[3].data(),
                                zero[4].data(), zero[5].data(), zero[6].data()};
    PoseBatchGradient from_one{one[0].data(), one[1].data(), one[2].data(), one[3].data(),
                               one[4].data(), one[5].data(), one[6].data()};
    energy->evaluate(all, scratch.data(), &from_zero);
    energy->evaluate(all, scratch.data(), &from_one);
    bool adds = true;
    for (int k = 0; k < 7; ++k)
      for (std::size_t i = 0; i < sizes[k]; ++i)
        adds = adds && std::abs(one[k][i] - 1.0 - zero[k][i]) <= 1e-9 * (1 + std::abs(zero[k][i]));
    if (!adds) result.failures.push_back("assigns a gradient buffer instead of adding into it (PoseBatchGradient: +=)");
  }

  // Gradients against central differences: through the kinematics, and in contact space.
  for (std::int64_t b = 0; b < B; ++b) {
    const std::vector<double> pose(q.begin() + b * c.kinematics().q_size(), q.begin() + (b + 1) * c.kinematics().q_size());
    check_gradient_into(check_gradient(c.tangent_function(*energy, pose), std::vector<double>(T, 0.0), options.step,
                                       options.gradient_scale),
                        options, "pose " + std::to_string(b) + " (tangent space)", result);
    const PoseBatch one = c.batch(pose);
    const std::vector<double> x(one.contact_points, one.contact_points + 3 * one.contacts);
    check_gradient_into(check_gradient(c.contact_function(*energy, pose), x, options.step, options.gradient_scale),
                        options, "pose " + std::to_string(b) + " (contact space)", result);
  }

  // The CUDA twin is compared where this build and machine have one.
  if (!cuda_available()) {
    result.notes.push_back("CUDA: not compared (" + cuda_device_description() + ")");
  } else {
    try {
      if (energy->prepare_cuda(c.setup(), B))
        compare_energy_cuda(*energy, c, q, 1e-4, result);
      else
        result.notes.push_back("CUDA: the energy has no CUDA twin (prepare_cuda returned false)");
    } catch (const std::exception& e) {
      result.failures.push_back(std::string("CUDA: ") + e.what());
    }
  }
  return result;
}

// ---- optimizers --------------------------------------------------------------------------

namespace {

// B poses of a rigid body with two joints in [-1, 1]: cost |t - t*|^2 + |log(R*^T R)|^2 +
// |j - j*|^2 with a different target per pose, minimized on the pose manifold.
class ShiftedPoses final : public BatchProblem {
 public:
  ShiftedPoses(std::int64_t batch, std::uint64_t seed) : batch_(batch), target_(batch * 9) {
    Rng rng(mix_seed(seed, 3));
    for (double& x : target_) x = 0.3 * rng.normal();
    for (std::int64_t b = 0; b < batch; ++b)
      for (int j = 7; j < 9; ++j) target_[b * 9 + j] = std::clamp(target_[b * 9 + j], -0.8, 0.8);
  }
  std::int64_t batch() const override { return batch_; }
  int ambient_dim() const override { return 9; }  // translation, quaternion, 2 joints
  int tangent_dim() const override { return 8; }
  std::vector<TangentGroup> tangent_groups() const override {
    return {{TangentKind::kTranslation, 3}, {TangentKind::kRotation, 3}, {TangentKind::kJoints, 2}};
  }
  std::vector<double> start() const {
    std::vector<double> q(batch_ * 9, 0.0);
    for (std::int64_t b = 0; b < batch_; ++b) q[b * 9 + 3] = 1;
    return q;
  }
  void evaluate(const double* q, double* cost, double* grad, const unsigned char* active) override {
    for (std::int64_t b = 0; b < batch_; ++b) {
      if (active && !active[b]) continue;
      const double* x = q + b * 9;
      const double* t = &target_[b * 9];
      double c = 0, g[8];
      for (int i = 0; i < 3; ++i) c += (x[i] - t[i]) * (x[i] - t[i]), g[i] = 2 * (x[i] - t[i]);
      // Rotation: the target is the rotation vector t[3..5]; the error is the vector part of
      // q_target^-1 * q (small-angle), cost 4 |v|^2, gradient (body frame) about 4 v.
      const double n = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
      const double w = x[3] / n, v[3] = {x[4] / n, x[5] / n, x[6] / n};
      const double angle = std::sqrt(t[3] * t[3] + t[4] * t[4] + t[5] * t[5]);
      const double s = angle > 0 ? std::sin(angle / 2) / angle : 0.5;
      const double tw = std::cos(angle / 2), tv[3] = {s * t[3], s * t[4], s * t[5]};
      // e = conj(target) * q: e_w = tw w + tv.v, e_v = tw v - w tv - tv x v
      const double ew = tw * w + tv[0] * v[0] + tv[1] * v[1] + tv[2] * v[2];
      double ev[3] = {tw * v[0] - w * tv[0] - (tv[1] * v[2] - tv[2] * v[1]),
                      tw * v[1] - w * tv[1] - (tv[2] * v[0] - tv[0] * v[2]),
                      tw * v[2] - w * tv[2] - (tv[0] * v[1] - tv[1] * v[0])};
      const double sign = ew < 0 ? -1 : 1;
      for (int i = 0; i < 3; ++i) ev[i] *= sign;
      // d e_v / d omega (right perturbation q * exp(omega/2)) = (e_w I + [e_v]x) / 2, so the
      // gradient of 4 |e_v|^2 is 4 e_w e_v (the cross term is orthogonal to e_v).
      const double ews = sign * ew;
      for (int i = 0; i < 3; ++i) c += 4 * ev[i] * ev[i], g[3 + i] = 4 * ews * ev[i];
      for (int j = 0; j < 2; ++j) c += (x[7 + j] - t[7 + j]) * (x[7 + j] - t[7 + j]), g[6 + j] = 2 * (x[7 + j] - t[7 + j]);
      cost[b] = c;
      if (grad) std::copy(g, g + 8, grad + b * 8);
    }
  }
  void retract(const double* q, const double* delta, double* q_out, std::int64_t count) const override {
    for (std::int64_t b = 0; b < count; ++b) {
      const double* x = q + b * 9;
      const double* d = delta + b * 8;
      double* o = q_out + b * 9;
      for (int i = 0; i < 3; ++i) o[i] = x[i] + d[i];
      const double angle = std::sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]);
      const double s = angle > 0 ? std::sin(angle / 2) / angle : 0.5, dw = std::cos(angle / 2);
      const double dv[3] = {s * d[3], s * d[4], s * d[5]};
      // q * dq
      o[3] = x[3] * dw - x[4] * dv[0] - x[5] * dv[1] - x[6] * dv[2];
      o[4] = x[3] * dv[0] + x[4] * dw + x[5] * dv[2] - x[6] * dv[1];
      o[5] = x[3] * dv[1] - x[4] * dv[2] + x[5] * dw + x[6] * dv[0];
      o[6] = x[3] * dv[2] + x[4] * dv[1] - x[5] * dv[0] + x[6] * dw;
      const double n = std::sqrt(o[3] * o[3] + o[4] * o[4] + o[5] * o[5] + o[6] * o[6]);
      for (int i = 3; i < 7; ++i) o[i] /= n;
      for (int j = 7; j < 9; ++j) o[j] = std::clamp(x[j] + d[j - 1], -1.0, 1.0);
    }
  }

 private:
  std::int64_t batch_;
  std::vector<double> target_;  // [B][9]: translation, rotation vector (3, in slots 3..5), -, joints
};

}  // namespace

Conformance check_optimizer(const Registry& registry, const nlohmann::json& block, const ConformanceOptions& options) {
  Conformance result;
  std::unique_ptr<Optimizer> optimizer = build_checked<Optimizer>(registry, block, options, result);
  if (!optimizer) return result;
  ShiftedPoses problem(options.batch, options.seed);
  std::vector<double> q = problem.start(), start_cost(options.batch), end_cost(options.batch);
  problem.evaluate(q.data(), start_cost.data(), nullptr, nullptr);
  OptimizerReport report;
  try {
    report = optimizer->minimize(problem, q.data(), {});
  } catch (const std::exception& e) {
    result.failures.push_back(std::string("minimize throws on the kit's problem: ") + e.what());
    return result;
  }
  if (!all_finite(q)) result.failures.push_back("leaves a non-finite pose");
  problem.evaluate(q.data(), end_cost.data(), nullptr, nullptr);
  for (std::int64_t b = 0; b < options.batch; ++b)
    if (!(end_cost[b] < 0.5 * start_cost[b]))
      result.failures.push_back("pose " + std::to_string(b) + ": cost " + std::to_string(start_cost[b]) + " -> " +
                                std::to_string(end_cost[b]) + " (expected at most half)");
  std::int64_t poses = 0;
  for (const std::int64_t n : report.poses_by_termination) poses += n;
  if (poses != options.batch)
    result.failures.push_back("poses_by_termination counts " + std::to_string(poses) + " poses, the batch has " +
                              std::to_string(options.batch) + " (OptimizerReport::tally)");
  if (report.mean_cost.empty() || std::abs(report.mean_cost.front() - mean_of(start_cost)) > 1e-9 * (1 + mean_of(start_cost)))
    result.failures.push_back("mean_cost does not start from the batch's mean start cost");
  else if (!(report.final_cost() <= report.initial_cost()))
    result.failures.push_back("the reported final cost is above the initial cost");
  if (report.evaluations <= 0 || report.calls <= 0) result.failures.push_back("reports no evaluations or calls");
  if (report.message.empty()) result.failures.push_back("reports no message (why it stopped, in its own words)");
  if (optimizer->has_cuda()) result.notes.push_back("CUDA: minimize_cuda is not exercised by the kit");
  return result;
}

// ---- contact models ----------------------------------------------------------------------

Conformance check_contact_model(const Registry& registry, const nlohmann::json& block,
                                const ConformanceOptions& options) {
  Conformance result;
  std::unique_ptr<ContactModel> model = build_checked<ContactModel>(registry, block, options, result);
  if (!model) return result;
  const Friction friction{0.5, 0.1};
  try {
    model->check(friction);
  } catch (const std::exception& e) {
    result.failures.push_back(std::string("refuses mu = 0.5, mu2 = 0.1: ") + e.what());
  }
  if (!(model->delta() >= 0 && model->delta() <= M_PI / 4))
    result.failures.push_back("delta() = " + std::to_string(model->delta()) + " is not in [0, pi/4]");

  // m contacts on a unit sphere (inward normals), K directions, a random dE/dw.
  const int m = 3;
  const std::int64_t K = 32;
  Rng rng(mix_seed(options.seed, 5));
  std::vector<double> pn(6 * m);
  for (int i = 0; i < m; ++i) {
    double v[3], len = 0;
    for (double& x : v) x = rng.normal(), len += x * x;
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) pn[3 * i + c] = v[c] / len, pn[3 * m + 3 * i + c] = -v[c] / len;
  }
  const Directions directions = sample_directions(K, options.seed);
  const std::vector<double> u(directions.values.begin(), directions.values.end());
  std::vector<double> gw(6 * K);
  for (double& x : gw) x = rng.normal();
  const auto energy = [&](const std::vector<double>& x, std::vector<double>* grad) {
    SupportArgs<double> a;
    a.m = m;
    a.p = x.data();
    a.n = x.data() + 3 * m;
    a.u = u.data();
    a.K = K;
    std::vector<double> w(6 * K);
    a.w = w.data();
    model->support(friction, a);
    double e = 0;
    for (std::int64_t i = 0; i < 6 * K; ++i) e += gw[i] * w[i];
    if (grad) {
      std::vector<double> gp(3 * m), gn(3 * m);
      SupportVjpArgs<double> v{a, gw.data(), gp.data(), gn.data()};
      model->support_vjp(friction, v);
      grad->assign(gp.begin(), gp.end());
      grad->insert(grad->end(), gn.begin(), gn.end());
    }
    return e;
  };
  std::vector<double> grad;
  const double value = energy(pn, &grad);
  if (!std::isfinite(value) || !all_finite(grad)) result.failures.push_back("support or its VJP is not finite");
  check_gradient_into(check_gradient(energy, pn, options.step, 1e-2), options, "the support VJP", result);

  // Float and double paths compute the same function.
  {
    const std::vector<float> pf(pn.begin(), pn.end());
    std::vector<float> wf(6 * K);
    std::vector<double> wd(6 * K);
    SupportArgs<float> a{1, m, pf.data(), pf.data() + 3 * m, directions.values.data(), K, wf.data()};
    SupportArgs<double> ad{1, m, pn.data(), pn.data() + 3 * m, u.data(), K, wd.data()};
    model->support(friction, a);
    model->support(friction, ad);
    double worst = 0, largest = 1e-9;
    for (std::int64_t i = 0; i < 6 * K; ++i) worst = std::max(worst, std::abs(wf[i] - wd[i])), largest = std::max(largest, std::abs(wd[i]));
    if (!(worst <= 1e-4 * largest))
      result.failures.push_back("support in float and double differ by " + std::to_string(worst / largest) + " (relative)");
  }
  if (!cuda_available()) {
    result.notes.push_back("CUDA: not compared (" + cuda_device_description() + ")");
    return result;
  }
  // support_cuda and support_vjp_cuda against the CPU's float path.
  try {
    const std::vector<float> pf(pn.begin(), pn.end()), gwf(gw.begin(), gw.end());
    std::vector<float> w(6 * K), gp(3 * m), gn(3 * m);
    SupportArgs<float> a{1, m, pf.data(), pf.data() + 3 * m, directions.values.data(), K, w.data()};
    model->support(friction, a);
    model->support_vjp(friction, SupportVjpArgs<float>{a, gwf.data(), gp.data(), gn.data()});
    DeviceStream stream;
    DeviceArray<float> dp, du, dgw, dw(6 * K), dgp(3 * m), dgn(3 * m);
    dp.upload(pf), du.upload(directions.values), dgw.upload(gwf);
    SupportArgs<float> da{1, m, dp.data(), dp.data() + 3 * m, du.data(), K, dw.data()};
    if (!model->support_cuda(friction, da, stream.get())) {
      result.notes.push_back("CUDA: the model has no CUDA twin (support_cuda returned false)");
      return result;
    }
    const bool vjp = model->support_vjp_cuda(friction, SupportVjpArgs<float>{da, dgw.data(), dgp.data(), dgn.data()},
                                             stream.get());
    stream.synchronize();
    const double error = relative_difference(dw.download(6 * K), to_double(w));
    if (!(error <= 1e-4)) result.failures.push_back("CUDA: support differs from the CPU's by " + std::to_string(error));
    if (vjp) {
      std::vector<float> device_g = dgp.download(3 * m), cpu_g = gp;
      const std::vector<float> device_n = dgn.download(3 * m);
      device_g.insert(device_g.end(), device_n.begin(), device_n.end());
      cpu_g.insert(cpu_g.end(), gn.begin(), gn.end());
      const double vjp_error = relative_difference(device_g, to_double(cpu_g));
      if (!(vjp_error <= 1e-4))
        result.failures.push_back("CUDA: the support VJP differs from the CPU's by " + std::to_string(vjp_error));
    }
    result.notes.push_back("CUDA: support_cuda compared with support");
  } catch (const std::exception& e) {
    result.failures.push_back(std::string("CUDA: ") + e.what());
  }
  return result;
}

}  // namespace dexwrench::testing
