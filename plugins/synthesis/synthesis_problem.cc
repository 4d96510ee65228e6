#include "synthesis_problem.h"

#include <algorithm>

namespace dexwrench {

void SynthesisProblem::Adjoint::resize(std::int64_t B, int m, int S, int T) {
  x.resize(3 * m * B);
  p.resize(3 * m * B);
  n.resize(3 * m * B);
  d.resize(m * B);
  c.resize(3 * S * B);
  cd.resize(S * B);
  t.resize(T * B);
}

void SynthesisProblem::Adjoint::zero() {
  for (auto* v : {&x, &p, &n, &d, &c, &cd, &t}) std::fill(v->begin(), v->end(), 0.0);
}

PoseBatchGradient SynthesisProblem::Adjoint::view() {
  return {x.data(), p.data(), n.data(), d.data(), c.data(), cd.data(), t.data()};
}

double sphere_distance_horizon(const std::vector<WeightedEnergy>& energies) {
  double horizon = 0;
  for (const WeightedEnergy& e : energies) horizon = std::max(horizon, e.energy->sphere_distance_horizon());
  return energies.empty() ? kNoHorizon : horizon;
}

SynthesisProblem::SynthesisProblem(const Kinematics& kinematics, std::vector<int> fingers,
                                   const ObjectGeometry& object, std::vector<WeightedEnergy>& energies,
                                   std::int64_t batch, const ObjectGeometry* surroundings)
    : kinematics_(kinematics),
      fingers_(std::move(fingers)),
      object_(object),
      surroundings_(surroundings ? *surroundings : object),
      energies_(energies),
      batch_(batch),
      m_(static_cast<int>(fingers_.size())),
      S_(kinematics.sphere_count()),
      T_(kinematics.tangent_size()) {
  queries_.resize(m_ * batch_);
  surface_points_.resize(3 * m_ * batch_);
  surface_normals_.resize(3 * m_ * batch_);
  contact_distance_.resize(m_ * batch_);
  sphere_distance_.resize(S_ * batch_);
  sphere_gradient_.resize(3 * S_ * batch_);
  for (const CollisionSphere& s : kinematics.model().spheres) sphere_radii_.push_back(s.radius);
  energy_costs_.assign(energies_.size() * batch_, 0.0);
  dense_costs_.assign(energies_.size() * batch_, 0.0);
  scratch_cost_.resize(batch_);
  total_.resize(batch_, m_, S_, T_);
  scratch_.resize(batch_, m_, S_, T_);
  d_contacts_.resize(3 * m_ * batch_);
  d_spheres_.resize(3 * S_ * batch_);
  for (WeightedEnergy& e : energies_) resampling_.add(e.energy->resampling());
}

void SynthesisProblem::evaluate(const double* q, double* cost, double* grad, const unsigned char* active) {
  ++evaluations_;
  const int D = kinematics_.q_size();
  std::vector<std::int64_t> rows;
  for (std::int64_t b = 0; b < batch_; ++b)
    if (active == nullptr || active[b]) rows.push_back(b);
  const std::int64_t A = static_cast<std::int64_t>(rows.size());
  if (A == batch_) {
    evaluate_dense(q, A, cost, grad, nullptr);
    for (std::size_t e = 0; e < energies_.size(); ++e)
      std::copy(&dense_costs_[e * batch_], &dense_costs_[e * batch_] + A, &energy_costs_[e * batch_]);
    return;
  }
  // Some poses only (per-pose optimizers, line searches): gather, evaluate, scatter.
  gathered_q_.resize(A * D);
  gathered_cost_.resize(A);
  gathered_grad_.resize(A * T_);
  for (std::int64_t a = 0; a < A; ++a) std::copy(q + rows[a] * D, q + (rows[a] + 1) * D, &gathered_q_[a * D]);
  evaluate_dense(gathered_q_.data(), A, gathered_cost_.data(), grad ? gathered_grad_.data() : nullptr, rows.data());
  for (std::int64_t a = 0; a < A; ++a) {
    cost[rows[a]] = gathered_cost_[a];
    if (grad) std::copy(&gathered_grad_[a * T_], &gathered_grad_[(a + 1) * T_], grad + rows[a] * T_);
    for (std::size_t e = 0; e < energies_.size(); ++e) energy_costs_[e * batch_ + rows[a]] = dense_costs_[e * batch_ + a];
  }
}

void SynthesisProblem::evaluate_dense(const double* q, std::int64_t A, double* cost, double* grad,
                                      const std::int64_t* rows) {
  const std::int64_t B = A;
  const bool want_gradient = grad != nullptr;
  if (A == 0) return;

  // Kinematics and object queries for every pose (cheap next to the energies' sums).
  kinematics_.forward(q, static_cast<int>(B), fingers_, state_);
  object_.query(state_.contacts.data(), m_ * B, queries_.data(), want_gradient);
  for (std::int64_t i = 0; i < m_ * B; ++i) {
    std::copy(queries_[i].closest, queries_[i].closest + 3, &surface_points_[3 * i]);
    std::copy(queries_[i].normal, queries_[i].normal + 3, &surface_normals_[3 * i]);
    contact_distance_[i] = queries_[i].distance;
  }
  surroundings_.signed_distance(state_.spheres.data(), S_ * B, sphere_distance_.data(),
                                want_gradient ? sphere_gradient_.data() : nullptr, sphere_distance_horizon(energies_));

  PoseBatch poses;
  poses.batch = B;
  poses.contacts = m_;
  poses.spheres = S_;
  poses.tangent = T_;
  poses.q = q;
  poses.contact_points = state_.contacts.data();
  poses.surface_points = surface_points_.data();
  poses.surface_normals = surface_normals_.data();
  poses.contact_distance = contact_distance_.data();
  poses.sphere_centres = state_.spheres.data();
  poses.sphere_radii = sphere_radii_.data();
  poses.sphere_distance = sphere_distance_.data();
  poses.active = nullptr;
  poses.rows = rows;

  // The weighted sum: each energy into zeroed scratch, then scaled into the totals.
  std::fill(cost, cost + B, 0.0);
  if (want_gradient) total_.zero();
  for (std::size_t e = 0; e < energies_.size(); ++e) {
    const double w = energies_[e].weight;
    std::fill(scratch_cost_.begin(), scratch_cost_.end(), 0.0);
    PoseBatchGradient view;
    if (want_gradient) {
      scratch_.zero();
      view = scratch_.view();
    }
    energies_[e].energy->evaluate(poses, scratch_cost_.data(), want_gradient ? &view : nullptr);
    for (std::int64_t b = 0; b < B; ++b) {
      dense_costs_[e * batch_ + b] = scratch_cost_[b];
      cost[b] += w * scratch_cost_[b];
    }
    if (!want_gradient) continue;
    const auto axpy = [w](std::vector<double>& to, const std::vector<double>& from) {
      for (std::size_t i = 0; i < to.size(); ++i) to[i] += w * from[i];
    };
    axpy(total_.x, scratch_.x);
    axpy(total_.p, scratch_.p);
    axpy(total_.n, scratch_.n);
    axpy(total_.d, scratch_.d);
    axpy(total_.c, scratch_.c);
    axpy(total_.cd, scratch_.cd);
    axpy(total_.t, scratch_.t);
  }
  if (!want_gradient) return;

  // Chain rule through the object queries: dE/dx += J_p^T dE/dp + J_n^T dE/dn + dE/dd (-n).
  for (std::int64_t i = 0; i < m_ * B; ++i)
    query_adjoint(queries_[i], &total_.x[3 * i], &total_.p[3 * i], &total_.n[3 * i], total_.d[i], &d_contacts_[3 * i]);
  for (std::int64_t i = 0; i < S_ * B; ++i)
    for (int c = 0; c < 3; ++c)
      d_spheres_[3 * i + c] = total_.c[3 * i + c] + total_.cd[i] * sphere_gradient_[3 * i + c];

  // ... and through the kinematics, plus the direct terms.
  kinematics_.backward(state_, d_spheres_.data(), d_contacts_.data(), grad);
  for (std::int64_t i = 0; i < B * T_; ++i) grad[i] += total_.t[i];
}

void SynthesisProblem::retract(const double* q, const double* delta, double* q_out, std::int64_t count) const {
  kinematics_.retract(q, delta, static_cast<int>(count), q_out);
}

std::vector<TangentGroup> SynthesisProblem::hand_tangent_groups(const HandModel& hand) {
  std::vector<TangentGroup> groups = {{TangentKind::kTranslation, 3}, {TangentKind::kRotation, 3}};
  int next = 0;
  bool consecutive = !hand.dof_groups.empty();
  for (const DofGroup& group : hand.dof_groups) {
    for (int dof : group.dofs) consecutive = consecutive && dof == next++;
  }
  if (consecutive && next == hand.dof_count()) {
    for (const DofGroup& group : hand.dof_groups)
      groups.push_back({TangentKind::kJoints, static_cast<int>(group.dofs.size())});
  } else if (hand.dof_count() > 0) {
    groups.push_back({TangentKind::kJoints, hand.dof_count()});
  }
  return groups;
}

}  // namespace dexwrench
