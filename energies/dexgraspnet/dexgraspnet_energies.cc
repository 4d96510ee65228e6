#include "dexgraspnet_energies.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/random.h"
#include "force_closure.h"

namespace dexwrench::dgn {
namespace {

using V = Vec3<double>;

int draw_index(Rng& rng, int n) { return std::min(n - 1, static_cast<int>(rng.uniform() * n)); }

}  // namespace

// ---- the contact sample ------------------------------------------------------------

void ContactSample::ensure(std::int64_t poses) {
  const auto have = static_cast<std::int64_t>(current_.size()) / k_;
  if (poses <= have) return;
  current_.resize(poses * k_);
  previous_.resize(poses * k_);
  for (std::int64_t p = have; p < poses; ++p) {
    Rng rng(mix_seed(seed_, static_cast<std::uint64_t>(p)));
    for (int i = 0; i < k_; ++i) current_[p * k_ + i] = draw_index(rng, candidates_);
  }
}

const int* ContactSample::of(std::int64_t pose) {
  ensure(pose + 1);
  return &current_[pose * k_];
}

void ContactSample::propose(std::uint64_t seed, std::int64_t batch) {
  ensure(batch);
  std::copy(current_.begin(), current_.begin() + batch * k_, previous_.begin());
  for (std::int64_t p = 0; p < batch; ++p) {
    Rng rng(mix_seed(mix_seed(seed_ ^ 0xD6E8FEB86659FD93ull, seed), static_cast<std::uint64_t>(p)));
    for (int i = 0; i < k_; ++i)
      if (rng.uniform() < switch_) current_[p * k_ + i] = draw_index(rng, candidates_);
  }
}

void ContactSample::settle(const unsigned char* keep, std::int64_t batch) {
  ensure(batch);
  for (std::int64_t p = 0; p < batch; ++p)
    if (!keep[p]) std::copy_n(&previous_[p * k_], k_, &current_[p * k_]);
}

// ---- E_fc + w E_dis ---------------------------------------------------------------------

ContactEnergy::ContactEnergy(int contacts, double switch_probability, double distance_weight, bool normal_gradient,
                             nlohmann::json candidates, std::uint64_t seed, std::string where)
    : k_(contacts),
      switch_(switch_probability),
      distance_weight_(distance_weight),
      normal_gradient_(normal_gradient),
      candidates_block_(std::make_unique<nlohmann::json>(std::move(candidates))),
      seed_(seed),
      where_(std::move(where)) {}

ContactEnergy::~ContactEnergy() = default;

// A setup without an object (a run of several objects prepares each object's energies apart
// on the CPU; see evaluate) is taken; evaluating without one is refused.
constexpr const char* kNoObject =
    "needs the object it was prepared with, which a batch of several objects in one launch (the CUDA "
    "backend) does not give; on the CPU each object is prepared apart";

void ContactEnergy::prepare(const SynthesisSetup& setup) {
  geometry_ = setup.geometry;
  if (candidates_block_->is_null()) {  // the fingers' contact points
    candidate_points_.clear();
    for (const HandFinger& f : setup.hand.fingers) candidate_points_.push_back({f.link, {f.center[0], f.center[1], f.center[2]}});
  } else {
    candidate_points_ = candidate_points(setup.hand, *candidates_block_, where_ + ".candidates");
  }
  points_ = std::make_unique<LinkPoints>(setup.hand, candidate_points_);
  sample_ = std::make_unique<ContactSample>(k_, points_->count(), switch_, seed_);
}

void ContactEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  require(geometry_ != nullptr, std::string("energy.dgn_contact: ") + kNoObject);
  const std::int64_t B = poses.batch;
  const int C = points_->count(), k = k_;
  const std::vector<double>& all = points_->forward(poses.q, static_cast<int>(B));
  x_.resize(3 * k * B);
  queries_.resize(k * B);
  for (std::int64_t b = 0; b < B; ++b) {
    const int* index = sample_->of(poses.pose_of(b));
    for (int i = 0; i < k; ++i) std::copy_n(&all[3 * (C * b + index[i])], 3, &x_[3 * (k * b + i)]);
  }
  geometry_->query(x_.data(), k * B, queries_.data(), gradient != nullptr && normal_gradient_);
  if (gradient) d_points_.assign(3 * C * B, 0.0);
  std::vector<double> n(3 * k), gx(3 * k);
  for (std::int64_t b = 0; b < B; ++b) {
    if (!poses.is_active(b)) continue;
    double distance = 0;
    for (int i = 0; i < k; ++i) {
      std::copy_n(queries_[k * b + i].normal, 3, &n[3 * i]);
      distance += std::abs(queries_[k * b + i].distance);
    }
    cost[b] = force_closure(k, &x_[3 * k * b], n.data(), gradient ? gx.data() : nullptr) + distance_weight_ * distance;
    if (!gradient) continue;
    const int* index = sample_->of(poses.pose_of(b));
    // With normal_gradient: dE_fc/dn_i = 2 F + 2 x_i x tau, chained through dn/dx.
    V force{0, 0, 0}, torque{0, 0, 0};
    if (normal_gradient_)
      for (int i = 0; i < k; ++i) {
        force = force + load3(&n[3 * i]);
        torque = torque + cross(load3(&n[3 * i]), load3(&x_[3 * (k * b + i)]));
      }
    for (int i = 0; i < k; ++i) {
      // d|d|/dx = sign(d) dd/dx, dd/dx = -n (inward normals).
      const SurfacePoint& s = queries_[k * b + i];
      const double sign = s.distance > 0 ? 1.0 : (s.distance < 0 ? -1.0 : 0.0);
      double* to = &d_points_[3 * (C * b + index[i])];
      for (int c = 0; c < 3; ++c) to[c] += gx[3 * i + c] - distance_weight_ * sign * n[3 * i + c];
      if (!normal_gradient_) continue;
      const V gn = 2.0 * force + 2.0 * cross(load3(&x_[3 * (k * b + i)]), torque);
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) to[c] += s.dnormal_dx[3 * r + c] * (r == 0 ? gn.x : r == 1 ? gn.y : gn.z);
    }
  }
  if (gradient) points_->add_backward(d_points_.data(), gradient->tangent);
}

// ---- E_pen -------------------------------------------------------------------------------

void SurfacePenetrationEnergy::prepare(const SynthesisSetup& setup) {
  has_object_ = setup.object != nullptr;
  samples_ = has_object_ ? surface_samples(*setup.object, count_, seed_) : std::vector<double>{};
}

void SurfacePenetrationEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  require(has_object_, std::string("energy.dgn_penetration: ") + kNoObject);
  const int S = poses.spheres, N = static_cast<int>(samples_.size() / 3);
#pragma omp parallel for schedule(static)
  for (std::int64_t b = 0; b < poses.batch; ++b) {
    if (!poses.is_active(b)) continue;
    const double* c = poses.sphere_centres + 3 * S * b;
    // Samples outside the spheres' bounding box are inside none.
    V lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (int s = 0; s < S; ++s) {
      const double r = poses.sphere_radii[s];
      lo = {std::min(lo.x, c[3 * s] - r), std::min(lo.y, c[3 * s + 1] - r), std::min(lo.z, c[3 * s + 2] - r)};
      hi = {std::max(hi.x, c[3 * s] + r), std::max(hi.y, c[3 * s + 1] + r), std::max(hi.z, c[3 * s + 2] + r)};
    }
    double total = 0;
    for (int j = 0; j < N; ++j) {
      const V p = load3(&samples_[3 * j]);
      if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) continue;
      double deepest = 0;
      int which = -1;
      for (int s = 0; s < S; ++s) {
        const double depth = poses.sphere_radii[s] - norm(p - load3(c + 3 * s));
        if (depth > deepest) deepest = depth, which = s;
      }
      if (which < 0) continue;
      total += deepest;
      if (gradient) {  // d(r - |p - c|)/dc = (p - c) / |p - c|
        const V d = p - load3(c + 3 * which);
        const double len = norm(d);
        if (len > 1e-12) add3(gradient->sphere_centres + 3 * (S * b + which), (1.0 / len) * d);
      }
    }
    cost[b] = total;
  }
}

// ---- E_spen ------------------------------------------------------------------------------

KeypointSelfPenetrationEnergy::KeypointSelfPenetrationEnergy(nlohmann::json keypoints, double threshold, std::string where)
    : block_(std::make_unique<nlohmann::json>(std::move(keypoints))), threshold_(threshold), where_(std::move(where)) {}

KeypointSelfPenetrationEnergy::~KeypointSelfPenetrationEnergy() = default;

void KeypointSelfPenetrationEnergy::prepare(const SynthesisSetup& setup) {
  std::vector<LinkPoint> points;
  if (block_->is_null()) {  // the collision spheres' centres
    for (const CollisionSphere& sphere : setup.hand.spheres)
      points.push_back({sphere.link, {sphere.center[0], sphere.center[1], sphere.center[2]}});
  } else {
    points = keypoints(setup.hand, *block_, where_ + ".keypoints");
  }
  points_ = std::make_unique<LinkPoints>(setup.hand, points);
}

void KeypointSelfPenetrationEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  const std::int64_t B = poses.batch;
  const int K = points_->count();
  const std::vector<double>& k = points_->forward(poses.q, static_cast<int>(B));
  if (gradient) d_points_.assign(3 * K * B, 0.0);
  for (std::int64_t b = 0; b < B; ++b) {
    if (!poses.is_active(b)) continue;
    double total = 0;
    for (int i = 0; i < K; ++i)
      for (int j = i + 1; j < K; ++j) {
        const V d = load3(&k[3 * (K * b + i)]) - load3(&k[3 * (K * b + j)]);
        const double len = norm(d);
        // Coincident points are one point (DexGraspNet: distances below 1e-6 count as 1e6).
        if (len < 1e-6 || len >= threshold_) continue;
        total += 2 * (threshold_ - len);  // the pair (i, j) and the pair (j, i)
        if (gradient) {
          const V g = (-2.0 / len) * d;
          add3(&d_points_[3 * (K * b + i)], g);
          add3(&d_points_[3 * (K * b + j)], -1.0 * g);
        }
      }
    cost[b] = total;
  }
  if (gradient) points_->add_backward(d_points_.data(), gradient->tangent);
}

}  // namespace dexwrench::dgn
