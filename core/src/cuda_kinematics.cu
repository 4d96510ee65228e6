// CudaKinematics: kinematics_loops.h on the device, one thread per pose.
#include <cuda_runtime.h>

#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/cuda_check.cuh"
#include "dexwrench/device.h"

namespace dexwrench {
namespace {

constexpr int kThreads = 128;

unsigned blocks_for(std::int64_t n) { return static_cast<unsigned>((n + kThreads - 1) / kThreads); }

struct DeviceTables {
  kin::Tables<float> tables;
  const kin::PointRow<float>* spheres;
  const kin::PointRow<float>* contacts;
  int L, S, m, D, T;
};

__global__ void forward_kernel(DeviceTables k, const float* __restrict__ q, std::int64_t N,
                               float* __restrict__ poses, float* __restrict__ spheres,
                               float* __restrict__ contacts) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= N) return;
  float* link = poses + 12 * k.L * b;
  kin::forward_links(k.tables, q + k.D * b, link);
  for (int s = 0; s < k.S; ++s) kin::place_point(link, k.spheres[s], spheres + 3 * (k.S * b + s));
  for (int c = 0; c < k.m; ++c) kin::place_point(link, k.contacts[c], contacts + 3 * (k.m * b + c));
}

__global__ void backward_kernel(DeviceTables k, std::int64_t N, const float* __restrict__ poses,
                                const float* __restrict__ spheres, const float* __restrict__ contacts,
                                const float* __restrict__ d_spheres, const float* __restrict__ d_contacts,
                                float* __restrict__ acc, float* __restrict__ grad) {
  const std::int64_t b = static_cast<std::int64_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (b >= N) return;
  const float* link = poses + 12 * k.L * b;
  float* a = acc + 6 * k.L * b;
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
  DeviceArray<float> poses, sphere_points, contact_points, acc;
  DeviceTables tables{};
  std::int64_t rows = 0;
};

CudaKinematics::CudaKinematics(const Kinematics& kinematics, const std::vector<int>& fingers)
    : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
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
  d.acc.resize(6 * links_ * rows);
  d.sphere_points.resize(3 * spheres_ * rows);
  d.contact_points.resize(3 * contacts_ * rows);
  d.rows = rows;
}

void CudaKinematics::forward(const float* q, std::int64_t N, void* stream) {
  if (N <= 0) return;
  Impl& d = *impl_;
  forward_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      d.tables, q, N, d.poses.data(), d.sphere_points.data(), d.contact_points.data());
  check_launch("kinematics forward");
}

void CudaKinematics::backward(const float* d_spheres, const float* d_contacts, float* grad, std::int64_t N,
                              void* stream) {
  if (N <= 0) return;
  Impl& d = *impl_;
  backward_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(
      d.tables, N, d.poses.data(), d.sphere_points.data(), d.contact_points.data(), d_spheres, d_contacts,
      d.acc.data(), grad);
  check_launch("kinematics backward");
}

void CudaKinematics::retract(const float* q, const float* delta, float* out, std::int64_t N,
                             void* stream) const {
  if (N <= 0) return;
  retract_kernel<<<blocks_for(N), kThreads, 0, static_cast<cudaStream_t>(stream)>>>(impl_->tables, q, delta,
                                                                                      out, N);
  check_launch("kinematics retract");
}

const float* CudaKinematics::link_poses() const { return impl_->poses.data(); }
const float* CudaKinematics::spheres() const { return impl_->sphere_points.data(); }
const float* CudaKinematics::contacts() const { return impl_->contact_points.data(); }
const float* CudaKinematics::sphere_radii() const { return impl_->radii.data(); }

}  // namespace dexwrench
