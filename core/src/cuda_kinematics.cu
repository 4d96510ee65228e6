// CudaKinematics: kinematics_loops.h on the device, one thread per pose.
#include <cuda_runtime.h>

#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"

namespace dexwrench {
namespace {

constexpr int kThreads = 128;
// A pose's link poses and adjoint sums live in the thread's local memory, which the hardware
// interleaves across a warp (coalesced, cached), rather than in rows of global memory that a
// warp touches 32 lines apart. Hands have 20-30 links.
constexpr int kMaxLinks = 64;
// Points a thread stages in shared memory at a time (forward_kernel).
constexpr int kChunk = 8;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

struct DeviceTables {
  kin::Tables<float> tables;
  const kin::PointRow<float>* spheres;
  const kin::PointRow<float>* contacts;
  int L, S, m, D, T;
};

// Rows [first, first + count) of points [N][P][3]: points c0 .. c0 + w of every pose, placed by
// each thread into shared memory and stored by the block together (a pose's w points are one
// run of 3w floats, so a warp's stores are a few runs, not 32 scattered words).
__device__ void store_points(const float* link, const kin::PointRow<float>* rows, int P, std::int64_t first,
                             int count, float* stage, float* out) {
  const int t = threadIdx.x, n = blockDim.x;
  for (int c0 = 0; c0 < P; c0 += kChunk) {
    const int w = min(kChunk, P - c0);
    __syncthreads();  // the stage is free (the last chunk stored, q read)
    if (t < count)
      for (int s = 0; s < w; ++s) kin::place_point(link, rows[c0 + s], stage + 3 * (kChunk * t + s));
    __syncthreads();
    for (int i = t; i < count * 3 * w; i += n) {
      const int b = i / (3 * w), r = i - b * 3 * w;
      out[3 * (P * (first + b) + c0) + r] = stage[3 * kChunk * b + r];
    }
  }
}

// One thread per pose; q is loaded through shared memory (coalesced), the link poses stay in
// local memory and are written out, [12 L][N] (pose fastest, coalesced), only for the gradient.
__global__ void forward_kernel(DeviceTables k, const float* __restrict__ q, std::int64_t N,
                               float* __restrict__ poses, float* __restrict__ spheres,
                               float* __restrict__ contacts) {
  extern __shared__ float stage[];  // [n][D] q, then [n][3 kChunk] points
  const int t = threadIdx.x, n = blockDim.x;
  const std::int64_t first = static_cast<std::int64_t>(blockIdx.x) * n;
  const int count = static_cast<int>(min(static_cast<std::int64_t>(n), N - first));
  for (int i = t; i < count * k.D; i += n) stage[i] = q[first * k.D + i];
  __syncthreads();
  float link[12 * kMaxLinks];
  if (t < count) {
    kin::forward_links(k.tables, stage + k.D * t, link);
    if (poses)
      for (int i = 0; i < 12 * k.L; ++i) poses[i * N + first + t] = link[i];
  }
  store_points(link, k.spheres, k.S, first, count, stage, spheres);
  store_points(link, k.contacts, k.m, first, count, stage, contacts);
}

__global__ void backward_kernel(DeviceTables k, std::int64_t N, const float* __restrict__ poses,
                                const float* __restrict__ spheres, const float* __restrict__ contacts,
                                const float* __restrict__ d_spheres, const float* __restrict__ d_contacts,
                                float* __restrict__ grad) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= N) return;
  float link[12 * kMaxLinks], a[6 * kMaxLinks];
  for (int i = 0; i < 12 * k.L; ++i) link[i] = poses[i * N + b];
  for (int i = 0; i < 6 * k.L; ++i) a[i] = 0.0f;
  if (d_spheres)
    for (int s = 0; s < k.S; ++s) {
      const std::int64_t i = 3 * (k.S * b + s);
      kin::add_point_adjoint(a, link + 9, k.spheres[s].link, spheres + i, d_spheres + i);
    }
  if (d_contacts)
    for (int c = 0; c < k.m; ++c) {
      const std::int64_t i = 3 * (k.m * b + c);
      kin::add_point_adjoint(a, link + 9, k.contacts[c].link, contacts + i, d_contacts + i);
    }
  kin::backward_links(k.tables, link, a, grad + k.T * b);
}

__global__ void retract_kernel(DeviceTables k, const float* __restrict__ q,
                               const float* __restrict__ delta, float* __restrict__ out, std::int64_t N) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= N) return;
  kin::retract_pose(k.tables, q + k.D * b, delta + k.T * b, out + k.D * b);
}

}  // namespace

struct CudaKinematics::Impl {
  DeviceArray<kin::JointRow<float>> joints;
  DeviceArray<kin::TermRow<float>> terms;
  DeviceArray<kin::PointRow<float>> spheres, contacts;
  DeviceArray<float> lower, upper, radii;
  DeviceArray<float> poses, sphere_points, contact_points;  // poses [12 L][rows]
  DeviceTables tables{};
  std::int64_t rows = 0;
};

CudaKinematics::CudaKinematics(const Kinematics& kinematics, const std::vector<int>& fingers)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  require(kinematics.link_count() <= kMaxLinks, "backend cuda: the hand has " +
                                                   std::to_string(kinematics.link_count()) +
                                                   " links; the CUDA kinematics takes up to " +
                                                   std::to_string(kMaxLinks));
  // forward_kernel's q stage, kThreads x D floats, within the 48 kB of shared memory a block gets.
  require(kinematics.q_size() * kThreads * static_cast<int>(sizeof(float)) <= 48 * 1024,
          "backend cuda: the hand has " + std::to_string(kinematics.dof_count()) +
              " degrees of freedom; the CUDA kinematics takes up to " +
              std::to_string(48 * 1024 / (kThreads * static_cast<int>(sizeof(float))) - 7));
  // The CPU tables in float.
  const TablesIn<float> t = tables_in<float>(kinematics, fingers);
  d.joints.upload(t.joints);
  d.terms.upload(t.terms);
  d.spheres.upload(t.spheres);
  d.contacts.upload(t.contacts);
  d.lower.upload(t.lower);
  d.upper.upload(t.upper);
  d.radii.upload(t.radii);
  links_ = kinematics.link_count();
  spheres_ = kinematics.sphere_count();
  contacts_ = static_cast<int>(fingers.size());
  d.tables = {{d.joints.data(), static_cast<int>(t.joints.size()), d.terms.data(), kinematics.dof_count(),
               d.lower.data(), d.upper.data()},
              d.spheres.data(), d.contacts.data(), links_, spheres_, contacts_,
              kinematics.q_size(), kinematics.tangent_size()};
}

CudaKinematics::~CudaKinematics() = default;

void CudaKinematics::reserve(std::int64_t rows) {
  Impl& d = *impl_;
  if (rows <= d.rows) return;
  d.poses.resize(12 * links_ * rows);
  d.sphere_points.resize(3 * spheres_ * rows);
  d.contact_points.resize(3 * contacts_ * rows);
  d.rows = rows;
}

void CudaKinematics::forward(const float* q, std::int64_t N, bool for_gradient, void* stream) {
  if (N <= 0) return;
  Impl& d = *impl_;
  const std::size_t shared = sizeof(float) * kThreads * std::max(d.tables.D, 3 * kChunk);
  forward_kernel<<<blocks_for(N), kThreads, shared, static_cast<cudaStream_t>(stream)>>>(
      d.tables, q, N, for_gradient ? d.poses.data() : nullptr, d.sphere_points.data(), d.contact_points.data());
  check_launch("kinematics forward");
  forward_rows_ = for_gradient ? N : 0;
}

void CudaKinematics::backward(const float* d_spheres, const float* d_contacts, float* grad, std::int64_t N,
                              void* stream) {
  if (N <= 0) return;
  require(forward_rows_ == N, "CudaKinematics::backward: the last forward was not for the gradient of these rows");
  Impl& d = *impl_;
  backward_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      d.tables, N, d.poses.data(), d.sphere_points.data(), d.contact_points.data(), d_spheres, d_contacts, grad);
  check_launch("kinematics backward");
}

void CudaKinematics::retract(const float* q, const float* delta, float* out, std::int64_t N,
                             void* stream) const {
  if (N <= 0) return;
  retract_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(impl_->tables, q, delta,
                                                                                      out, N);
  check_launch("kinematics retract");
}

const float* CudaKinematics::spheres() const { return impl_->sphere_points.data(); }
const float* CudaKinematics::contacts() const { return impl_->contact_points.data(); }
const float* CudaKinematics::sphere_radii() const { return impl_->radii.data(); }

}  // namespace dexwrench
