#include "task_energy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "dexwrench/error.h"
#include "task_kernels.cuh"

namespace dexwrench {

void TaskEnergy::prepare(const SynthesisSetup& setup) {
  model_ = &setup.contact;
  friction_ = setup.friction;
  normalize_ = setup.normalize;
  model_->check(friction_);
  K_ = setup.directions.count;
  m_ = static_cast<int>(setup.fingers.size());
  u_.assign(setup.directions.values.begin(), setup.directions.values.end());
  targets_ = tws_support_all(setup.tws, setup.directions);
}

const char* TaskEnergy::name() const {
  return distance_ == TaskDistance::kCosine ? "energy.task_cosine" : "energy.task_l2";
}

void TaskEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  const int m = poses.contacts;
  const std::int64_t K = K_;
  const bool cosine = distance_ == TaskDistance::kCosine;
  // The active poses, packed, with their contacts in the normalized frame.
  std::vector<std::int64_t> rows;
  for (std::int64_t b = 0; b < poses.batch; ++b)
    if (poses.is_active(b)) rows.push_back(b);
  const std::int64_t A = static_cast<std::int64_t>(rows.size());
  require(m > 0 || A == 0, "contacts: expected at least one contact");
  std::vector<double> p(3 * m * A), n(3 * m * A), w(6 * K * A);
  for (std::int64_t a = 0; a < A; ++a) {
    const double* pb = poses.surface_points + 3 * m * rows[a];
    double center[3], scale;
    task_terms::normalization_frame(pb, m, normalize_, center, scale);
    task_terms::apply_normalization(center, scale, pb, m, &p[3 * m * a]);
    std::copy(poses.surface_normals + 3 * m * rows[a], poses.surface_normals + 3 * m * (rows[a] + 1), &n[3 * m * a]);
  }
  SupportArgs<double> args;
  args.batch = A;
  args.m = m;
  args.p = p.data();
  args.n = n.data();
  args.u = u_.data();
  args.K = K;
  args.w = w.data();
  model_->support(friction_, args);

  // Cost per pose and its adjoint with respect to every support point.
  std::vector<double> gw(gradient ? 6 * K * A : 0, 0.0);
#pragma omp parallel for schedule(static)
  for (std::int64_t a = 0; a < A; ++a) {
    double energy = 0;
    for (std::int64_t k = 0; k < K; ++k)
      task_terms::add_direction(cosine, &w[6 * K * a], targets_.data(), K, k, energy,
                                gradient ? &gw[6 * K * a] : nullptr);
    cost[rows[a]] = energy;
  }
  if (!gradient) return;

  // Back through the support mapping and the normalization of each pose.
  std::vector<double> gp(3 * m * A), gn(3 * m * A);
  SupportVjpArgs<double> vjp;
  vjp.forward = args;
  vjp.gw = gw.data();
  vjp.gp = gp.data();
  vjp.gn = gn.data();
  model_->support_vjp(friction_, vjp);
  for (std::int64_t a = 0; a < A; ++a) {
    const std::int64_t b = rows[a];
    task_terms::add_normalization_vjp(poses.surface_points + 3 * m * b, m, normalize_, &gp[3 * m * a],
                                      gradient->surface_points + 3 * m * b);
    for (int i = 0; i < 3 * m; ++i) gradient->surface_normals[3 * m * b + i] += gn[3 * m * a + i];
  }
}

bool TaskEnergy::prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) {
  (void)setup;
#ifndef DEXWRENCH_WITH_CUDA
  (void)max_batch;
  return false;
#else
  require(model_ != nullptr, std::string(name()) + ": prepare_cuda before prepare");
  require(m_ <= kMaxCudaContacts, std::string(name()) + ": the CUDA backend takes at most " +
                                      std::to_string(kMaxCudaContacts) + " contacts, the task has " +
                                      std::to_string(m_));
  require(max_batch >= 0, std::string(name()) + ": max_batch must be >= 0, got " + std::to_string(max_batch));
  const std::vector<float> targets(targets_.begin(), targets_.end());
  u_device_.upload(setup.directions.values);
  targets_device_.upload(targets);
  const std::size_t B = static_cast<std::size_t>(max_batch), K = static_cast<std::size_t>(K_),
                    m = static_cast<std::size_t>(m_);
  p_device_.resize(3 * m * B);
  w_device_.resize(6 * K * B);
  gw_device_.resize(6 * K * B);
  gp_device_.resize(3 * m * B);
  gn_device_.resize(3 * m * B);
  // The arrays only grow: the poses they hold now at the run's m and K.
  const std::size_t w_rows = K > 0 ? w_device_.size() / (6 * K) : B, p_rows = m > 0 ? p_device_.size() / (3 * m) : B;
  max_batch_ = static_cast<std::int64_t>(std::min(w_rows, p_rows));
  return true;
#endif
}

void TaskEnergy::evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                               void* stream) const {
  const std::string where = name();
  require(poses.batch <= max_batch_, where + ": evaluate_cuda of " + std::to_string(poses.batch) +
                                         " poses, prepared for " + std::to_string(max_batch_));
  require(poses.contacts == m_, where + ": prepared for " + std::to_string(m_) + " contacts, evaluated with " +
                                    std::to_string(poses.contacts));
  if (poses.batch <= 0) return;
  require(m_ > 0, "contacts: expected at least one contact");
  task_terms::CudaArgs a;
  a.cosine = distance_ == TaskDistance::kCosine;
  a.normalize = normalize_;
  a.batch = poses.batch;
  a.m = m_;
  a.K = K_;
  a.surface_points = poses.surface_points;
  a.surface_normals = poses.surface_normals;
  a.u = u_device_.data();
  a.targets = targets_device_.data();
  a.p = p_device_.data();
  a.w = w_device_.data();
  a.gw = gw_device_.data();
  a.gp = gp_device_.data();
  a.gn = gn_device_.data();
  a.cost = cost;
  if (gradient) {
    require(gradient->surface_points != nullptr && gradient->surface_normals != nullptr,
            where + ": the gradient needs its surface_points and surface_normals buffers");
    a.gradient = true;
    a.grad_p = gradient->surface_points;
    a.grad_n = gradient->surface_normals;
  }

  // (a) contacts in the normalized frame, (b) the GWS support points w.
  task_terms::launch_normalize(a, stream);
  SupportArgs<float> args;
  args.batch = a.batch;
  args.m = a.m;
  args.p = a.p;
  args.n = a.surface_normals;
  args.u = a.u;
  args.K = a.K;
  args.w = a.w;
  require(model_->support_cuda(friction_, args, stream),
          where + ": the contact model's support_cuda failed (no CUDA kernels in its plugin, or a launch error)");
  // (c) cost per pose, and gw = dE/dw when the gradient is asked.
  task_terms::launch_cost(a, stream);
  if (!gradient) return;

  // (d) back through the support mapping (overwrites gp, gn), then the normalization.
  SupportVjpArgs<float> vjp;
  vjp.forward = args;
  vjp.gw = a.gw;
  vjp.gp = a.gp;
  vjp.gn = a.gn;
  require(model_->support_vjp_cuda(friction_, vjp, stream),
          where + ": the contact model's support_vjp_cuda failed for " + std::to_string(m_) +
              " contacts (no CUDA adjoint in its plugin, too many contacts for it, or a launch error)");
  task_terms::launch_backward(a, stream);
}

#ifndef DEXWRENCH_WITH_CUDA
namespace task_terms {
namespace {
[[noreturn]] void no_cuda() { throw Error("energy.task: built without CUDA"); }
}  // namespace
void launch_normalize(const CudaArgs&, void*) { no_cuda(); }
void launch_cost(const CudaArgs&, void*) { no_cuda(); }
void launch_backward(const CudaArgs&, void*) { no_cuda(); }
}  // namespace task_terms
#endif

}  // namespace dexwrench
