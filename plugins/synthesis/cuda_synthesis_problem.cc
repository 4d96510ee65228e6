#include "cuda_synthesis_problem.h"

#include <algorithm>

#include "cuda_synthesis_kernels.h"
#include "dexwrench/error.h"

namespace dexwrench {
namespace {

// The seven adjoint buffers of N rows inside one contiguous block (PoseBatchGradient order).
DevicePoseBatchGradient adjoint_view(float* block, std::int64_t N, int m, int S) {
  DevicePoseBatchGradient g;
  g.contact_points = block;
  g.surface_points = g.contact_points + 3 * m * N;
  g.surface_normals = g.surface_points + 3 * m * N;
  g.contact_distance = g.surface_normals + 3 * m * N;
  g.sphere_centres = g.contact_distance + m * N;
  g.sphere_distance = g.sphere_centres + 3 * S * N;
  g.tangent = g.sphere_distance + S * N;
  return g;
}

std::int64_t adjoint_size(std::int64_t N, int m, int S, int T) { return N * (10 * m + 4 * S + T); }

}  // namespace

CudaSynthesisProblem::CudaSynthesisProblem(const Kinematics& kinematics, std::vector<int> fingers,
                                           std::vector<ObjectGroup> groups, std::vector<WeightedEnergy>& energies,
                                           const SynthesisSetup& setup)
    : kinematics_(kinematics),
      fingers_(std::move(fingers)),
      groups_(std::move(groups)),
      energies_(energies),
      setup_(setup),
      m_(static_cast<int>(fingers_.size())),
      S_(kinematics.sphere_count()),
      T_(kinematics.tangent_size()),
      D_(kinematics.q_size()),
      device_kinematics_(kinematics, fingers_) {
  for (const ObjectGroup& group : groups_) {
    require(group.contacts && group.spheres && group.count > 0,
            "backend cuda: an object group needs its geometry and at least one pose");
    require(group.contacts->prepare_cuda() && group.spheres->prepare_cuda(),
            "backend cuda: the geometry plugin has no CUDA path (use \"geometry\": {\"type\": \"geometry.bvh\"})");
    batch_ += group.count;
  }
  for (WeightedEnergy& e : energies_) resampling_.add(e.energy->resampling());
  // Several objects: one launch for all where the geometry plugin can (each pose's object
  // on the device); else one launch per object.
  if (groups_.size() > 1) {
    std::vector<const ObjectGeometry*> contacts, spheres;
    std::vector<std::int32_t> pose_object;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      contacts.push_back(groups_[g].contacts);
      spheres.push_back(groups_[g].spheres);
      pose_object.insert(pose_object.end(), groups_[g].count, static_cast<std::int32_t>(g));
    }
    contact_set_ = groups_[0].contacts->make_set_cuda(contacts, pose_object);
    sphere_set_ = groups_[0].spheres->make_set_cuda(spheres, pose_object);
    // Energies that read each pose's own object (their CUDA paths) see the groups.
    for (const ObjectGroup& group : groups_) setup_.objects.push_back({group.mesh, group.contacts, group.count});
  }
}

std::vector<TangentGroup> CudaSynthesisProblem::tangent_groups() const {
  return SynthesisProblem::hand_tangent_groups(kinematics_.model());
}

void CudaSynthesisProblem::reserve(std::int64_t rows) {
  require(rows % std::max<std::int64_t>(batch_, 1) == 0,
          "backend cuda: evaluations take a multiple of the batch (" + std::to_string(batch_) + " poses)");
  if (rows <= rows_) return;
  device_kinematics_.reserve(rows);
  const std::int64_t mN = m_ * rows, SN = S_ * rows;
  closest_.resize(3 * mN);
  normal_.resize(3 * mN);
  distance_.resize(mN);
  dclosest_.resize(9 * mN);
  dnormal_.resize(9 * mN);
  sphere_distance_.resize(SN);
  sphere_gradient_.resize(3 * SN);
  total_.resize(adjoint_size(rows, m_, S_, T_));
  scratch_.resize(adjoint_size(rows, m_, S_, T_));
  scratch_cost_.resize(rows);
  energy_costs_.resize(energies_.size() * rows);
  d_contacts_.resize(3 * mN);
  d_spheres_.resize(3 * SN);
  for (std::size_t e = 0; e < energies_.size(); ++e)
    require(energies_[e].energy->prepare_cuda(setup_, rows),
            "energies[" + std::to_string(e) + "] (" + energies_[e].name + "): this energy has no CUDA kernels; "
            "use \"backend\": \"cpu\"");
  rows_ = rows;
}

// Every block of B rows repeats the groups: row i is pose i % B.
void CudaSynthesisProblem::queries(std::int64_t N, bool derivatives) {
  void* stream = stream_.get();
  const float* contacts = device_kinematics_.contacts();
  const float* spheres = device_kinematics_.spheres();
  // Spheres farther than every energy looks get a bound, not an exact query.
  const auto horizon = static_cast<float>(sphere_distance_horizon(energies_));
  if (contact_set_ && sphere_set_) {
    DeviceSurfaceQuery out{closest_.data(), normal_.data(), distance_.data(), dclosest_.data(), dnormal_.data()};
    contact_set_->query(contacts, m_ * N, m_, out, derivatives, stream);
    sphere_set_->signed_distance(spheres, S_ * N, S_, sphere_distance_.data(),
                                 derivatives ? sphere_gradient_.data() : nullptr, stream, horizon);
    return;
  }
  // Rows [row, row + rows) on one object.
  const auto query = [&](const ObjectGroup& group, std::int64_t row, std::int64_t rows) {
    const std::int64_t c = m_ * row, s = S_ * row;
    DeviceSurfaceQuery out{closest_.data() + 3 * c, normal_.data() + 3 * c, distance_.data() + c,
                           dclosest_.data() + 9 * c, dnormal_.data() + 9 * c};
    group.contacts->query_cuda(contacts + 3 * c, m_ * rows, out, derivatives, stream);
    group.spheres->signed_distance_cuda(spheres + 3 * s, S_ * rows, sphere_distance_.data() + s,
                                        derivatives ? sphere_gradient_.data() + 3 * s : nullptr, stream, horizon);
  };
  // One object: every row is on it, one launch. Else the rows repeat the batch N / B times,
  // its groups in order.
  if (groups_.size() == 1) return query(groups_[0], 0, N);
  for (std::int64_t block = 0; block < N; block += batch_) {
    std::int64_t row = block;
    for (const ObjectGroup& group : groups_) {
      query(group, row, group.count);
      row += group.count;
    }
  }
}

void CudaSynthesisProblem::check_rows(std::int64_t N) const {
  require(N > 0 && N <= rows_ && N % batch_ == 0,
          "backend cuda: evaluate of " + std::to_string(N) + " rows (reserved " + std::to_string(rows_) +
              ", batch " + std::to_string(batch_) + ")");
}

// What the energies see of N rows after kinematics and queries.
DevicePoseBatch CudaSynthesisProblem::pose_view(const float* q, std::int64_t N) const {
  DevicePoseBatch v{N, m_, S_, T_, D_, q, device_kinematics_.contacts(), closest_.data(), normal_.data(),
                    distance_.data(), device_kinematics_.spheres(), device_kinematics_.sphere_radii(),
                    sphere_distance_.data()};
  v.poses = batch_;  // the line search's rows repeat the batch: row i is pose i % batch
  return v;
}

void CudaSynthesisProblem::evaluate(const float* q, std::int64_t N, float* cost, float* grad) {
  check_rows(N);
  run(q, N, cost, grad, nullptr);
}

// The stages on the stream; with a clock, a mark before the first and after each one.
void CudaSynthesisProblem::run(const float* q, std::int64_t N, float* cost, float* grad, DeviceClock* clock) {
  void* stream = stream_.get();
  const bool gradient = grad != nullptr;
  last_rows_ = N;
  int mark = 0;
  const auto stage_done = [&] {
    if (clock) clock->mark(mark++, stream);
  };
  stage_done();

  // Kinematics and object queries.
  device_kinematics_.forward(q, N, gradient, stream);
  stage_done();
  queries(N, gradient);
  stage_done();

  // The weighted sum: each energy into zeroed scratch, then scaled into the totals.
  const DevicePoseBatch poses = pose_view(q, N);
  const std::int64_t A = adjoint_size(N, m_, S_, T_);
  DevicePoseBatchGradient scratch = adjoint_view(scratch_.data(), N, m_, S_);
  if (gradient) device_memset_async(total_.data(), 0, A * sizeof(float), stream);
  if (energies_.empty()) device_memset_async(cost, 0, N * sizeof(float), stream);
  for (std::size_t e = 0; e < energies_.size(); ++e) {
    if (gradient) device_memset_async(scratch_.data(), 0, A * sizeof(float), stream);
    energies_[e].energy->evaluate_cuda(poses, scratch_cost_.data(), gradient ? &scratch : nullptr, stream);
    const float w = static_cast<float>(energies_[e].weight);
    synthesis_cuda::weighted_cost(cost, scratch_cost_.data(), w, e == 0, energy_costs_.data() + e * N, N, stream);
    if (gradient) synthesis_cuda::axpy(total_.data(), scratch_.data(), w, A, stream);
    stage_done();
  }
  if (gradient) chain_rule(N, grad);
  stage_done();
}

// Back through the object queries, then the kinematics, plus the direct terms.
void CudaSynthesisProblem::chain_rule(std::int64_t N, float* grad) {
  void* stream = stream_.get();
  const DevicePoseBatchGradient total = adjoint_view(total_.data(), N, m_, S_);
  synthesis_cuda::chain_contacts(total.contact_points, total.surface_points, total.surface_normals,
                                 total.contact_distance, normal_.data(), dclosest_.data(), dnormal_.data(),
                                 d_contacts_.data(), m_ * N, stream);
  synthesis_cuda::chain_spheres(total.sphere_centres, total.sphere_distance, sphere_gradient_.data(),
                                d_spheres_.data(), S_ * N, stream);
  device_kinematics_.backward(d_spheres_.data(), d_contacts_.data(), grad, N, stream);
  synthesis_cuda::axpy(grad, total.tangent, 1.0f, T_ * N, stream);
}

void CudaSynthesisProblem::retract(const float* q, const float* delta, float* q_out, std::int64_t N) {
  device_kinematics_.retract(q, delta, q_out, N, stream_.get());
}

CudaSynthesisProblem::HostQueries CudaSynthesisProblem::contact_queries_host() {
  stream_.synchronize();
  const std::int64_t n = m_ * batch_;
  return {closest_.download(3 * n), normal_.download(3 * n), distance_.download(n)};
}

std::vector<double> CudaSynthesisProblem::energy_costs_host() {
  stream_.synchronize();
  const std::size_t E = energies_.size();
  std::vector<double> out(E * batch_);
  std::vector<float> row(batch_);
  for (std::size_t e = 0; e < E; ++e) {
    device_download(row.data(), energy_costs_.data() + e * last_rows_, batch_ * sizeof(float));
    std::copy(row.begin(), row.end(), out.begin() + e * batch_);
  }
  return out;
}

std::vector<std::pair<std::string, double>> CudaSynthesisProblem::time_stages(const float* q, std::int64_t N,
                                                                               bool gradient, int repeats) {
  check_rows(N);
  const std::size_t E = energies_.size();
  const int marks = static_cast<int>(E) + 4;
  DeviceClock clock(marks);
  DeviceArray<float> rows(N * D_);
  stream_.synchronize();
  for (std::int64_t block = 0; block < N; block += batch_)
    device_copy(rows.data() + block * D_, q, batch_ * D_ * sizeof(float));
  q = rows.data();
  DeviceArray<float> cost(N), grad(gradient ? N * T_ : 0);
  std::vector<std::vector<float>> samples(marks - 1);
  for (int r = 0; r < std::max(1, repeats) + 1; ++r) {
    run(q, N, cost.data(), gradient ? grad.data() : nullptr, &clock);
    if (r == 0) {  // warm-up
      stream_.synchronize();
      continue;
    }
    for (int i = 0; i + 1 < marks; ++i) samples[i].push_back(clock.elapsed_ms(i, i + 1));
  }
  std::vector<std::pair<std::string, double>> out;
  const auto median = [](std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return static_cast<double>(v[v.size() / 2]);
  };
  out.push_back({"kinematics", median(samples[0])});
  out.push_back({"object queries", median(samples[1])});
  for (std::size_t e = 0; e < E; ++e) out.push_back({energies_[e].name, median(samples[2 + e])});
  if (gradient) out.push_back({"chain rule + kinematics backward", median(samples[2 + E])});
  return out;
}

}  // namespace dexwrench

#ifndef DEXWRENCH_WITH_CUDA
namespace dexwrench::synthesis_cuda {
[[noreturn]] static void no_cuda() { throw Error("backend cuda: this dexwrench was built without CUDA"); }
void weighted_cost(float*, const float*, float, bool, float*, std::int64_t, void*) { no_cuda(); }
void axpy(float*, const float*, float, std::int64_t, void*) { no_cuda(); }
void chain_contacts(const float*, const float*, const float*, const float*, const float*, const float*,
                    const float*, float*, std::int64_t, void*) { no_cuda(); }
void chain_spheres(const float*, const float*, const float*, float*, std::int64_t, void*) { no_cuda(); }
}  // namespace dexwrench::synthesis_cuda
#endif
