#include "dexgraspnet_energies.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "dexwrench/cuda.h"
#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/parallel.h"
#include "dexwrench/random.h"
#include "dexgraspnet_kernels.cuh"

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
  ++version_;
  std::copy(current_.begin(), current_.begin() + batch * k_, previous_.begin());
  for (std::int64_t p = 0; p < batch; ++p) {
    Rng rng(mix_seed(mix_seed(seed_ ^ 0xD6E8FEB86659FD93ull, seed), static_cast<std::uint64_t>(p)));
    for (int i = 0; i < k_; ++i)
      if (rng.uniform() < switch_) current_[p * k_ + i] = draw_index(rng, candidates_);
  }
}

void ContactSample::reset() {
  ++version_;
  current_.clear();
  previous_.clear();
}

void ContactSample::settle(const unsigned char* keep, std::int64_t batch) {
  ensure(batch);
  ++version_;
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
  const bool chain_normals = gradient != nullptr && normal_gradient_;
  std::vector<double> n(3 * k), d(k), dn(chain_normals ? 9 * k : 0), g(3 * k);
  for (std::int64_t b = 0; b < B; ++b) {
    if (!poses.is_active(b)) continue;
    for (int i = 0; i < k; ++i) {
      const SurfacePoint& s = queries_[k * b + i];
      std::copy_n(s.normal, 3, &n[3 * i]);
      d[i] = s.distance;
      if (chain_normals) std::copy_n(s.dnormal_dx, 9, &dn[9 * i]);
    }
    cost[b] = contact_cost(k, distance_weight_, &x_[3 * k * b], n.data(), d.data(), chain_normals ? dn.data() : nullptr,
                           gradient ? g.data() : nullptr);
    if (!gradient) continue;
    const int* index = sample_->of(poses.pose_of(b));
    for (int i = 0; i < k; ++i) add3(&d_points_[3 * (C * b + index[i])], load3(&g[3 * i]));
  }
  if (gradient) points_->add_backward(d_points_.data(), gradient->tangent);
}

// ---- E_pen -------------------------------------------------------------------------------

double surface_penetration_cost_cpu(int S, int N, const double* samples, const double* radii, const double* c,
                                    double* gc) {
  using V = Vec3<double>;
  if (S <= 0) return 0;
  V lo, hi;  // samples outside the spheres' box are inside none
  spheres_box(S, radii, c, lo, hi);
  // A grid over the box, cells at least a sphere across (at most 32 an axis). Each sphere is
  // listed in every cell its box, grown by 1 nm, meets: a sample whose computed depth in a
  // sphere can be positive lies in that grown box, so its cell lists the sphere.
  double largest = 0;
  for (int s = 0; s < S; ++s) largest = std::max(largest, radii[s]);
  const double low[3] = {lo.x, lo.y, lo.z}, high[3] = {hi.x, hi.y, hi.z};
  const double h = std::max({2 * largest, (high[0] - low[0]) / 32, (high[1] - low[1]) / 32, (high[2] - low[2]) / 32, 1e-6});
  int dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<int>((high[a] - low[a]) / h) + 1;
  const auto index = [&](double x, int a) { return std::clamp(static_cast<int>((x - low[a]) / h), 0, dims[a] - 1); };
  const auto cell = [&](int i, int j, int k) { return (k * dims[1] + j) * dims[0] + i; };
  const int cells = dims[0] * dims[1] * dims[2];
  std::vector<int> start(cells + 1, 0), list;
  const double grow = 1e-9;
  const auto for_cells = [&](int s, const auto& visit) {
    const double* p = c + 3 * s;
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) from[a] = index(p[a] - radii[s] - grow, a), to[a] = index(p[a] + radii[s] + grow, a);
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i) visit(cell(i, j, k));
  };
  for (int s = 0; s < S; ++s) for_cells(s, [&](int q) { ++start[q + 1]; });
  for (int q = 0; q < cells; ++q) start[q + 1] += start[q];
  list.resize(start[cells]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int s = 0; s < S; ++s) for_cells(s, [&](int q) { list[fill[q]++] = s; });  // in sphere order
  double total = 0;
  for (int j = 0; j < N; ++j) {
    const V p = load3(samples + 3 * j);
    if (outside_box(p, lo, hi)) continue;
    const int q = cell(index(p.x, 0), index(p.y, 1), index(p.z, 2));
    double deepest = 0;  // as deepest_sphere, over the cell's spheres
    int which = -1;
    for (int e = start[q]; e < start[q + 1]; ++e) {
      const int s = list[e];
      const double d = radii[s] - norm(p - load3(c + 3 * s));
      if (d > deepest) deepest = d, which = s;
    }
    if (which < 0) continue;
    total += deepest;
    if (gc) add_depth_gradient(p, load3(c + 3 * which), gc + 3 * which);
  }
  return total;
}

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
    cost[b] = surface_penetration_cost_cpu(S, N, samples_.data(), poses.sphere_radii, poses.sphere_centres + 3 * S * b,
                                           gradient ? gradient->sphere_centres + 3 * S * b : nullptr);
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
  // Keypoints on one rigid body (a link and the links fixed to it) keep their distance at
  // every pose: their pairs add a constant, with no gradient (in float, the sum of their
  // rigid motions' round-off would be one).
  // Joints come in tree order (parents first), so one pass gives each link its body.
  const HandModel& hand = setup.hand;
  std::vector<int> rigid(hand.links.size());
  for (std::size_t l = 0; l < rigid.size(); ++l) rigid[l] = static_cast<int>(l);
  for (const HandJoint& j : hand.joints)
    if (j.type == JointType::kFixed) rigid[j.child_link] = rigid[j.parent_link];
  body_.clear();
  for (const LinkPoint& p : points) body_.push_back(rigid[p.link]);
  std::vector<double> q(points_->kinematics().q_size(), 0.0);
  q[3] = 1;  // any pose: the identity root, joints at zero
  const std::vector<double>& k = points_->forward(q.data(), 1);
  const int K = points_->count();
  constant_ = 0;
  for (int i = 0; i < K; ++i)
    for (int j = i + 1; j < K; ++j) {
      if (body_[i] != body_[j]) continue;
      const double pair[6] = {k[3 * i], k[3 * i + 1], k[3 * i + 2], k[3 * j], k[3 * j + 1], k[3 * j + 2]};
      constant_ += self_penetration_cost(2, threshold_, nullptr, pair, static_cast<double*>(nullptr));
    }
}

void KeypointSelfPenetrationEnergy::evaluate(const PoseBatch& poses, double* cost, PoseBatchGradient* gradient) const {
  const std::int64_t B = poses.batch;
  const int K = points_->count();
  const std::vector<double>& k = points_->forward(poses.q, static_cast<int>(B));
  if (gradient) d_points_.assign(3 * K * B, 0.0);
  for (std::int64_t b = 0; b < B; ++b) {
    if (!poses.is_active(b)) continue;
    cost[b] = constant_ + self_penetration_cost(K, threshold_, body_.data(), &k[3 * K * b],
                                                gradient ? &d_points_[3 * K * b] : nullptr);
  }
  if (gradient) points_->add_backward(d_points_.data(), gradient->tangent);
}

// ---- the CUDA paths -----------------------------------------------------------------------
// The same per-pose code (dexgraspnet_kernels.cuh) in float32, one thread per pose. Row b of a
// device batch is pose b, or pose b % poses where DevicePoseBatch::poses is set (rows that
// repeat the batch); only the contact energy has per-pose state (its indices). A launch of one
// object has it in setup.object/geometry, one of several in setup.objects. Buffers for
// max_batch rows are allocated in prepare_cuda; evaluate_cuda queues kernels on `stream`,
// except for the contact energy's index upload (see ContactEnergy::evaluate_cuda).

namespace {

// This plugin's kernels are built and a device is present.
bool with_cuda() {
#ifdef DEXWRENCH_WITH_CUDA
  return cuda_available();
#else
  return false;
#endif
}

// A fingerprint of a mesh's content (its surface samples depend on nothing else, given the
// count and the seed).
std::uint64_t mesh_fingerprint(const TriangleMesh& mesh) {
  std::uint64_t h = mix_seed(mesh.vertices.size(), mesh.triangles.size());
  for (const double v : mesh.vertices) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = mix_seed(h, bits);
  }
  for (const std::int32_t t : mesh.triangles) h = mix_seed(h, static_cast<std::uint32_t>(t));
  return h;
}

void check_rows(const char* who, std::int64_t rows, std::int64_t reserved) {
  require(rows <= reserved, std::string(who) + ": evaluate_cuda of " + std::to_string(rows) +
                                " rows, but prepare_cuda reserved " + std::to_string(reserved));
}

// A launch of several objects: each prepared for CUDA, with a geometry (and a mesh where
// `mesh` is asked) and at least one pose.
bool launch_objects_ready(const SynthesisSetup& setup, bool mesh) {
  if (setup.objects.empty()) return false;
  for (const SynthesisSetup::LaunchObject& o : setup.objects) {
    if (o.geometry == nullptr || o.poses <= 0 || (mesh && o.mesh == nullptr)) return false;
    // Handed const; prepare_cuda uploads the structure once (the synthesis problem already has).
    if (!const_cast<ObjectGeometry*>(o.geometry)->prepare_cuda()) return false;
  }
  return true;
}

}  // namespace

bool ContactEnergy::prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) {
  if (!with_cuda()) return false;
  objects_.reset();
  if (!setup.objects.empty()) {
    // Several objects: one set query for all rows, each on its pose's object.
    if (!launch_objects_ready(setup, false)) return false;
    std::vector<const ObjectGeometry*> geometries;
    for (const SynthesisSetup::LaunchObject& o : setup.objects) geometries.push_back(o.geometry);
    objects_ = geometries.front()->make_set_cuda(geometries, setup.pose_objects());
    if (!objects_) return false;
    sample_->reset();
  } else {
    // One object: the one this energy was prepared with.
    if (setup.geometry == nullptr || setup.geometry != geometry_) return false;
    // The setup hands the geometry const; prepare_cuda uploads its structure once (the synthesis
    // problem has already done so for its own queries of the same object).
    if (!const_cast<ObjectGeometry*>(geometry_)->prepare_cuda()) return false;
  }
  const int C = points_->count(), k = k_, T = setup.kinematics.tangent_size();
  const std::int64_t rows = std::max<std::int64_t>(max_batch, 1);
  cuda_points_ = std::make_unique<CudaKinematics>(points_->kinematics(), std::vector<int>{});
  cuda_points_->reserve(rows);
  x_cuda_.resize(3 * k * rows);
  closest_.resize(3 * k * rows);
  normal_.resize(3 * k * rows);
  distance_.resize(k * rows);
  dclosest_.resize(9 * k * rows);
  dnormal_.resize(9 * k * rows);
  g_.resize(3 * k * rows);
  d_points_cuda_.resize(3 * C * rows);
  tangent_.resize(T * rows);
  host_indices_.resize(k * rows);
  indices_.resize(k * rows);
  max_batch_ = rows;
  // Every row's indices now (row b: pose b), so that evaluations without proposals upload
  // nothing while their rows map stays the same (see evaluate_cuda).
  upload_indices(0);
  return true;
}

void ContactEnergy::evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                                  void* stream) const {
  const std::int64_t B = poses.batch;
  check_rows("energy.dgn_contact", B, max_batch_);
  const int C = points_->count(), k = k_;
  // The indices live on the host (the optimizer proposes and settles them there between
  // evaluations). After a propose or settle, or when the rows map changes, this evaluation
  // waits for `stream` and uploads them: one small synchronous host-to-device copy, k ints a
  // row. Such an evaluation cannot be captured in a CUDA graph. Optimizers that capture their
  // iterations (greedy_gd, bodex) never propose and evaluate once before they capture, which
  // uploads the rows map of their line search (b % poses) once; nothing is uploaded after.
  // The copy is a plain cudaMemcpy, ordered before the kernels queued next on `stream`
  // because DeviceStream's streams synchronize with the legacy default stream.
  const std::int64_t map = rows_map(poses.poses);
  if (sample_->version() != uploaded_version_ || map != uploaded_poses_) {
    device_synchronize(stream);  // the last evaluation's kernels are done with the indices
    upload_indices(map);
  }
  const bool chain_normals = gradient != nullptr && normal_gradient_;
  cuda_points_->forward(poses.q, B, gradient != nullptr, stream);
  launch_gather(B, C, k, cuda_points_->spheres(), indices_.data(), x_cuda_.data(), stream);
  const DeviceSurfaceQuery out{closest_.data(), normal_.data(), distance_.data(), dclosest_.data(), dnormal_.data()};
  if (objects_)  // point i is contact i % k of row i / k, on that row's object
    objects_->query(x_cuda_.data(), k * B, k, out, chain_normals, stream);
  else
    geometry_->query_cuda(x_cuda_.data(), k * B, out, chain_normals, stream);
  if (gradient) device_memset_async(d_points_cuda_.data(), 0, sizeof(float) * 3 * C * B, stream);
  ContactArgs a;
  a.batch = B;
  a.candidates = C;
  a.contacts = k;
  a.distance_weight = static_cast<float>(distance_weight_);
  a.indices = indices_.data();
  a.x = x_cuda_.data();
  a.normal = normal_.data();
  a.distance = distance_.data();
  a.dnormal_dx = chain_normals ? dnormal_.data() : nullptr;
  a.cost = cost;
  a.g = gradient ? g_.data() : nullptr;
  a.d_points = gradient ? d_points_cuda_.data() : nullptr;
  launch_contact(a, stream);
  if (!gradient) return;
  cuda_points_->backward(d_points_cuda_.data(), nullptr, tangent_.data(), B, stream);
  launch_add(gradient->tangent, tangent_.data(), static_cast<std::int64_t>(poses.tangent) * B, stream);
}

// The rows map of `poses` over the max_batch_ rows: 0 (row b is pose b) where b % poses is b.
std::int64_t ContactEnergy::rows_map(std::int64_t poses) const { return poses >= max_batch_ ? 0 : poses; }

// Row b's indices are those of pose b % poses (b with poses 0), for all max_batch_ rows.
void ContactEnergy::upload_indices(std::int64_t poses) const {
  for (std::int64_t b = 0; b < max_batch_; ++b) std::copy_n(sample_->of(poses > 0 ? b % poses : b), k_, &host_indices_[k_ * b]);
  indices_.upload(host_indices_.data(), k_ * max_batch_);
  uploaded_version_ = sample_->version();
  uploaded_poses_ = poses;
}

bool SurfacePenetrationEnergy::prepare_cuda(const SynthesisSetup& setup, std::int64_t) {
  // The kernel holds the spheres in shared memory.
  if (!with_cuda() || setup.kinematics.sphere_count() > kMaxPenetrationSpheres) return false;
  std::vector<float> samples;
  std::vector<int> offsets{0}, pose_object{0};  // one object: every pose on object 0
  if (!setup.objects.empty()) {
    // Several objects: each one's samples as prepare draws them for it alone (OpenMP over them).
    if (!launch_objects_ready(setup, true)) return false;
    // Objects of the last launch (by content: a launch that grows its rows, a restart round)
    // keep their samples; the others are drawn.
    const auto n = static_cast<std::int64_t>(setup.objects.size());
    std::vector<std::uint64_t> key(n);
    std::map<std::uint64_t, std::vector<double>> drawn;
    std::vector<std::int64_t> missing;
    for (std::int64_t o = 0; o < n; ++o) {
      key[o] = mesh_fingerprint(*setup.objects[o].mesh);
      if (drawn.count(key[o])) continue;
      const auto kept = sampled_.find(key[o]);
      if (kept != sampled_.end()) {
        drawn[key[o]] = std::move(kept->second);
      } else {
        drawn[key[o]] = {};  // drawn below
        missing.push_back(o);
      }
    }
    parallel_for(static_cast<std::int64_t>(missing.size()), [&](std::int64_t i) {
      const std::int64_t o = missing[i];
      drawn.at(key[o]) = surface_samples(*setup.objects[o].mesh, count_, seed_);  // distinct entries
    });
    for (std::int64_t o = 0; o < n; ++o) {
      const std::vector<double>& s = drawn.at(key[o]);
      samples.insert(samples.end(), s.begin(), s.end());
      offsets.push_back(static_cast<int>(samples.size() / 3));
    }
    sampled_ = std::move(drawn);
    const std::vector<std::int32_t> p = setup.pose_objects();
    pose_object.assign(p.begin(), p.end());
  } else {
    if (!has_object_ || setup.object == nullptr) return false;
    samples.assign(samples_.begin(), samples_.end());
    offsets.push_back(static_cast<int>(samples.size() / 3));
  }
  samples_cuda_.upload(samples);
  offsets_cuda_.upload(offsets);
  pose_object_cuda_.upload(pose_object);
  poses_ = static_cast<std::int64_t>(pose_object.size());
  return true;
}

void SurfacePenetrationEnergy::evaluate_cuda(const DevicePoseBatch& poses, float* cost, DevicePoseBatchGradient* gradient,
                                             void* stream) const {
  SurfacePenetrationArgs a;
  a.batch = poses.batch;
  a.spheres = poses.spheres;
  // Row b is pose b % poses_ (the launch's objects' poses; rows may repeat them).
  require(poses.poses == 0 || poses.poses == poses_ || poses_ == 1,
          "energy.dgn_penetration: evaluate_cuda of rows repeating " + std::to_string(poses.poses) +
              " poses, but prepare_cuda's objects have " + std::to_string(poses_));
  a.poses = poses_;
  a.pose_object = pose_object_cuda_.data();
  a.offsets = offsets_cuda_.data();
  a.points = samples_cuda_.data();
  a.radii = poses.sphere_radii;
  a.centres = poses.sphere_centres;
  a.cost = cost;
  a.gc = gradient ? gradient->sphere_centres : nullptr;
  launch_surface_penetration(a, stream);
}

bool KeypointSelfPenetrationEnergy::prepare_cuda(const SynthesisSetup& setup, std::int64_t max_batch) {
  if (!with_cuda()) return false;
  const std::int64_t rows = std::max<std::int64_t>(max_batch, 1);
  cuda_points_ = std::make_unique<CudaKinematics>(points_->kinematics(), std::vector<int>{});
  cuda_points_->reserve(rows);
  d_points_cuda_.resize(3 * points_->count() * rows);
  tangent_.resize(setup.kinematics.tangent_size() * rows);
  body_cuda_.upload(body_);
  max_batch_ = rows;
  return true;
}

void KeypointSelfPenetrationEnergy::evaluate_cuda(const DevicePoseBatch& poses, float* cost,
                                                  DevicePoseBatchGradient* gradient, void* stream) const {
  const std::int64_t B = poses.batch;
  check_rows("energy.dgn_self_penetration", B, max_batch_);
  const int K = points_->count();
  cuda_points_->forward(poses.q, B, gradient != nullptr, stream);
  if (gradient) device_memset_async(d_points_cuda_.data(), 0, sizeof(float) * 3 * K * B, stream);
  launch_self_penetration(B, K, static_cast<float>(threshold_), static_cast<float>(constant_), body_cuda_.data(),
                          cuda_points_->spheres(), cost,
                          gradient ? d_points_cuda_.data() : nullptr, stream);
  if (!gradient) return;
  cuda_points_->backward(d_points_cuda_.data(), nullptr, tangent_.data(), B, stream);
  launch_add(gradient->tangent, tangent_.data(), static_cast<std::int64_t>(poses.tangent) * B, stream);
}

#ifndef DEXWRENCH_WITH_CUDA
// Never reached: prepare_cuda returns false in builds without CUDA.
namespace {
[[noreturn]] void no_cuda(const char* who) { throw Error(std::string(who) + ": built without CUDA"); }
}  // namespace
void launch_gather(std::int64_t, int, int, const float*, const int*, float*, void*) { no_cuda("energy.dgn_contact"); }
void launch_contact(const ContactArgs&, void*) { no_cuda("energy.dgn_contact"); }
void launch_surface_penetration(const SurfacePenetrationArgs&, void*) { no_cuda("energy.dgn_penetration"); }
void launch_self_penetration(std::int64_t, int, float, float, const int*, const float*, float*, float*, void*) {
  no_cuda("energy.dgn_self_penetration");
}
void launch_add(float*, const float*, std::int64_t, void*) { no_cuda("energy.dgn"); }
#endif

}  // namespace dexwrench::dgn
