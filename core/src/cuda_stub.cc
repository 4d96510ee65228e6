// The CUDA backend's API in builds without CUDA: nothing is available.
#ifndef DEXWRENCH_WITH_CUDA
#include "dexwrench/cuda.h"
#include "dexwrench/cuda_kinematics.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"

namespace dexwrench {

bool cuda_available() { return false; }
std::string cuda_device_description() { return "this dexwrench was built without CUDA"; }
int cuda_device_count() { return 0; }
void cuda_use_device(int) {}

namespace {
[[noreturn]] void no_cuda() { throw Error("backend cuda: " + cuda_device_description()); }
}  // namespace

void* device_alloc(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  no_cuda();
}
void device_free(void*) {}
void device_upload(void*, const void*, std::size_t bytes) {
  if (bytes) no_cuda();
}
void device_download(void*, const void*, std::size_t bytes) {
  if (bytes) no_cuda();
}
void device_copy(void*, const void*, std::size_t bytes) {
  if (bytes) no_cuda();
}
void device_memset_async(void*, int, std::size_t bytes, void*) {
  if (bytes) no_cuda();
}
void device_synchronize(void*) { no_cuda(); }
std::size_t device_bytes_in_use() { return 0; }
std::size_t device_bytes_peak() { return 0; }
void device_reset_peak() {}
std::size_t device_card_bytes_in_use() { return 0; }
DeviceStream::DeviceStream() { no_cuda(); }
DeviceStream::~DeviceStream() = default;
DeviceClock::DeviceClock(int) { no_cuda(); }
DeviceClock::~DeviceClock() = default;
void DeviceClock::mark(int, void*) { no_cuda(); }
float DeviceClock::elapsed_ms(int, int) const { no_cuda(); }

struct CudaKinematics::Impl {};
CudaKinematics::CudaKinematics(const Kinematics&, const std::vector<int>&) { no_cuda(); }
CudaKinematics::~CudaKinematics() = default;
void CudaKinematics::reserve(std::int64_t) { no_cuda(); }
void CudaKinematics::forward(const float*, std::int64_t, bool, void*) { no_cuda(); }
void CudaKinematics::backward(const float*, const float*, float*, std::int64_t, void*) { no_cuda(); }
void CudaKinematics::retract(const float*, const float*, float*, std::int64_t, void*) const { no_cuda(); }
const float* CudaKinematics::spheres() const { return nullptr; }
const float* CudaKinematics::contacts() const { return nullptr; }
const float* CudaKinematics::sphere_radii() const { return nullptr; }

struct CudaGws::Impl {};
CudaGws::CudaGws(const Directions&, std::int64_t) { throw Error("backend cuda: " + cuda_device_description()); }
CudaGws::~CudaGws() = default;
void CudaGws::estimate(const ContactModel&, const Friction&, const float*, const float*, int, float*) {}
double CudaGws::time_support_ms(const ContactModel&, const Friction&, const float*, const float*, int,
                                int) {
  return 0;
}

}  // namespace dexwrench
#endif
