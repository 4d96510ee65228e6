// The CUDA backend's device buffers and timing (built only with CUDA).
#include <cuda_runtime.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <unordered_map>
#include <vector>

#include "dexwrench/cuda.h"
#include "dexwrench/device.h"
#include "dexwrench/error.h"

namespace dexwrench {
namespace {

void check(cudaError_t status, const char* what) {
  if (status != cudaSuccess)
    throw Error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(status));
}

// Sizes of live allocations (device_alloc is not on a hot path).
std::unordered_map<void*, std::size_t>& sizes() {
  static std::unordered_map<void*, std::size_t> map;
  return map;
}

}  // namespace

// ---- device memory -------------------------------------------------------------------

namespace {
std::atomic<std::size_t> bytes_in_use{0}, bytes_peak{0};
}  // namespace

void* device_alloc(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  void* pointer = nullptr;
  const cudaError_t status = cudaMalloc(&pointer, bytes);
  if (status != cudaSuccess)
    throw Error("CUDA: cannot allocate " + std::to_string(bytes) + " bytes on the device: " +
                cudaGetErrorString(status));
  const std::size_t now = bytes_in_use += bytes;
  std::size_t peak = bytes_peak.load();
  while (now > peak && !bytes_peak.compare_exchange_weak(peak, now)) {
  }
  sizes()[pointer] = bytes;
  return pointer;
}

void device_free(void* pointer) {
  if (pointer == nullptr) return;
  auto it = sizes().find(pointer);
  if (it != sizes().end()) {
    bytes_in_use -= it->second;
    sizes().erase(it);
  }
  cudaFree(pointer);
}

void device_upload(void* device, const void* host, std::size_t bytes) {
  if (bytes) check(cudaMemcpy(device, host, bytes, cudaMemcpyHostToDevice), "upload");
}
void device_download(void* host, const void* device, std::size_t bytes) {
  if (bytes) check(cudaMemcpy(host, device, bytes, cudaMemcpyDeviceToHost), "download");
}
void device_copy(void* to, const void* from, std::size_t bytes) {
  if (bytes) check(cudaMemcpy(to, from, bytes, cudaMemcpyDeviceToDevice), "copy");
}
void device_memset_async(void* device, int value, std::size_t bytes, void* stream) {
  if (bytes) check(cudaMemsetAsync(device, value, bytes, static_cast<cudaStream_t>(stream)), "memset");
}
void device_synchronize(void* stream) {
  check(cudaStreamSynchronize(static_cast<cudaStream_t>(stream)), "kernel");
}
std::size_t device_bytes_in_use() { return bytes_in_use.load(); }
std::size_t device_bytes_peak() { return bytes_peak.load(); }
void device_reset_peak() { bytes_peak = bytes_in_use.load(); }
std::size_t device_card_bytes_in_use() {
  std::size_t free = 0, total = 0;
  if (cudaMemGetInfo(&free, &total) != cudaSuccess) return 0;
  return total - free;
}

DeviceStream::DeviceStream() {
  if (!cuda_available()) throw Error("backend cuda: " + cuda_device_description());
  cudaStream_t stream = nullptr;
  // A blocking stream: plain cudaMemcpy on the legacy stream waits for its work, and it for them.
  check(cudaStreamCreate(&stream), "cudaStreamCreate");
  stream_ = stream;
}
DeviceStream::~DeviceStream() {
  if (stream_) cudaStreamDestroy(static_cast<cudaStream_t>(stream_));
}

DeviceClock::DeviceClock(int marks) {
  for (int i = 0; i < marks; ++i) {
    cudaEvent_t event = nullptr;
    check(cudaEventCreate(&event), "cudaEventCreate");
    events_.push_back(event);
  }
}
DeviceClock::~DeviceClock() {
  for (void* event : events_) cudaEventDestroy(static_cast<cudaEvent_t>(event));
}
void DeviceClock::mark(int index, void* stream) {
  check(cudaEventRecord(static_cast<cudaEvent_t>(events_.at(index)), static_cast<cudaStream_t>(stream)),
        "cudaEventRecord");
}
float DeviceClock::elapsed_ms(int from, int to) const {
  check(cudaEventSynchronize(static_cast<cudaEvent_t>(events_.at(to))), "cudaEventSynchronize");
  float ms = 0;
  check(cudaEventElapsedTime(&ms, static_cast<cudaEvent_t>(events_.at(from)),
                             static_cast<cudaEvent_t>(events_.at(to))),
        "cudaEventElapsedTime");
  return ms;
}

bool cuda_available() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess && count > 0;
}

int cuda_device_count() {
  int count = 0;
  return cudaGetDeviceCount(&count) == cudaSuccess ? count : 0;
}

void cuda_use_device(int index) { check(cudaSetDevice(index), "cudaSetDevice"); }

std::string cuda_device_description() {
  int count = 0;
  const cudaError_t status = cudaGetDeviceCount(&count);
  if (status != cudaSuccess || count == 0)
    return std::string("no CUDA device (") + cudaGetErrorString(status) + ")";
  int device = 0;
  cudaGetDevice(&device);
  cudaDeviceProp prop{};
  cudaGetDeviceProperties(&prop, device);
  return prop.name;
}

struct CudaGws::Impl {
  std::int64_t K = 0, max_batch = 1;
  DeviceArray<float> u, w, p, n;
  cudaStream_t stream = nullptr;
};

CudaGws::CudaGws(const Directions& u, std::int64_t max_batch) : impl_(std::make_unique<Impl>()) {
  if (!cuda_available()) throw Error("backend cuda: " + cuda_device_description());
  impl_->K = u.count;
  impl_->max_batch = max_batch;
  check(cudaStreamCreate(&impl_->stream), "cudaStreamCreate");
  impl_->u.resize(u.values.size());
  check(cudaMemcpy(impl_->u.data(), u.values.data(), u.values.size() * sizeof(float),
                   cudaMemcpyHostToDevice),
        "upload directions");
  impl_->w.resize(6 * static_cast<std::size_t>(u.count * max_batch));
}

CudaGws::~CudaGws() {
  if (impl_ && impl_->stream) cudaStreamDestroy(impl_->stream);
}

namespace {

SupportArgs<float> upload(CudaGws::Impl& impl, const float* p, const float* n, int m) {
  impl.p.resize(3 * m);
  impl.n.resize(3 * m);
  check(cudaMemcpy(impl.p.data(), p, 3 * m * sizeof(float), cudaMemcpyHostToDevice), "upload points");
  check(cudaMemcpy(impl.n.data(), n, 3 * m * sizeof(float), cudaMemcpyHostToDevice), "upload normals");
  SupportArgs<float> args;
  args.m = m;
  args.p = impl.p.data();
  args.n = impl.n.data();
  args.u = impl.u.data();
  args.K = impl.K;
  args.w = impl.w.data();
  return args;
}

void launch(const ContactModel& model, const Friction& friction, const SupportArgs<float>& args,
            cudaStream_t stream) {
  if (!model.support_cuda(friction, args, stream))
    throw Error("backend cuda: this contact model was built without CUDA");
}

}  // namespace

void CudaGws::estimate(const ContactModel& model, const Friction& friction, const float* p,
                       const float* n, int m, float* w_host) {
  model.check(friction);
  const SupportArgs<float> args = upload(*impl_, p, n, m);
  launch(model, friction, args, impl_->stream);
  check(cudaMemcpyAsync(w_host, impl_->w.data(), 6 * impl_->K * sizeof(float), cudaMemcpyDeviceToHost,
                        impl_->stream),
        "download points");
  check(cudaStreamSynchronize(impl_->stream), "support kernel");
}

double CudaGws::time_support_ms(const ContactModel& model, const Friction& friction, const float* p,
                                const float* n, int m, int repeats) {
  model.check(friction);
  const SupportArgs<float> args = upload(*impl_, p, n, m);
  cudaEvent_t begin, end;
  check(cudaEventCreate(&begin), "cudaEventCreate");
  check(cudaEventCreate(&end), "cudaEventCreate");
  for (int i = 0; i < 3; ++i) launch(model, friction, args, impl_->stream);  // warm up
  check(cudaStreamSynchronize(impl_->stream), "warm-up");
  std::vector<float> times;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    cudaEventRecord(begin, impl_->stream);
    launch(model, friction, args, impl_->stream);
    cudaEventRecord(end, impl_->stream);
    check(cudaEventSynchronize(end), "support kernel");
    float ms = 0;
    cudaEventElapsedTime(&ms, begin, end);
    times.push_back(ms);
  }
  cudaEventDestroy(begin);
  cudaEventDestroy(end);
  std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
  return times[times.size() / 2];
}

}  // namespace dexwrench
