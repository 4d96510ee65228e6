// The CUDA backend's shared pieces: device memory, and the float32 device views that
// energies, object queries and optimizers exchange on the GPU (DESIGN §1: the whole
// loop stays on the device). No CUDA header here: plain pointers and `void* stream`
// (a cudaStream_t), so that plugins compile the same with and without CUDA.
//
// Rules for GPU code in plugins:
//   - allocate in a `prepare_cuda`/constructor, never while evaluating: an evaluation may
//     run inside a captured CUDA graph, so it only queues kernels (and memsets) on `stream`;
//   - never synchronize inside an evaluation;
//   - compute the same function as the CPU code, through shared __host__ __device__ code.
//
//   DeviceArray<float> w(6 * K * batch);        // cudaMalloc, freed with the array
//   w.upload(host.data(), host.size());
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dexwrench {

// The most contacts per pose that the CUDA support adjoint takes (per-thread registers).
inline constexpr int kMaxCudaContacts = 8;

// ---- device memory (core/src/cuda.cu; builds without CUDA throw Error) ------------------

void* device_alloc(std::size_t bytes);  // throws Error naming the size
void device_free(void* pointer);
void device_upload(void* device, const void* host, std::size_t bytes);      // synchronous
void device_download(void* host, const void* device, std::size_t bytes);    // synchronous
void device_copy(void* to, const void* from, std::size_t bytes);             // device to device
void device_memset_async(void* device, int value, std::size_t bytes, void* stream);
void device_synchronize(void* stream);  // throws Error with the first kernel error
// (Launch checks: check_launch in dexwrench/cuda_check.cuh, for .cu files.)
// Bytes allocated through device_alloc now, and the most at any time (reset_peak: to now).
std::size_t device_bytes_in_use();
std::size_t device_bytes_peak();
void device_reset_peak();
// Bytes in use on the whole card (cudaMemGetInfo: total - free), the context included.
std::size_t device_card_bytes_in_use();

// A typed device allocation that only grows.
template <class T>
class DeviceArray {
 public:
  DeviceArray() = default;
  explicit DeviceArray(std::size_t n) { resize(n); }
  ~DeviceArray() { device_free(data_); }
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  DeviceArray(DeviceArray&& other) noexcept : data_(other.data_), size_(other.size_) {
    other.data_ = nullptr;
    other.size_ = 0;
  }

  void resize(std::size_t n) {
    if (n <= size_) return;
    device_free(data_);
    data_ = nullptr;
    size_ = 0;
    data_ = static_cast<T*>(device_alloc(n * sizeof(T)));
    size_ = n;
  }
  void upload(const T* host, std::size_t n) {
    resize(n);
    device_upload(data_, host, n * sizeof(T));
  }
  void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
  std::vector<T> download(std::size_t n) const {
    std::vector<T> host(n);
    device_download(host.data(), data_, n * sizeof(T));
    return host;
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

// A CUDA stream owned by a run (the one stream of the GPU loop).
class DeviceStream {
 public:
  DeviceStream();  // throws Error without CUDA
  ~DeviceStream();
  DeviceStream(const DeviceStream&) = delete;
  DeviceStream& operator=(const DeviceStream&) = delete;
  void* get() const { return stream_; }
  void synchronize() const { device_synchronize(stream_); }

 private:
  void* stream_ = nullptr;
};

// Device events for timing: marks on a stream, milliseconds between two of them.
class DeviceClock {
 public:
  explicit DeviceClock(int marks);  // throws Error without CUDA
  ~DeviceClock();
  DeviceClock(const DeviceClock&) = delete;
  DeviceClock& operator=(const DeviceClock&) = delete;
  void mark(int index, void* stream);
  float elapsed_ms(int from, int to) const;  // waits for mark `to`

 private:
  std::vector<void*> events_;
};

// ---- float32 device views of one evaluation (layouts as PoseBatch, energy.h) -------------

struct DevicePoseBatch {
  std::int64_t batch = 0;
  int contacts = 0;  // m
  int spheres = 0;   // S
  int tangent = 0;   // T
  int ambient = 0;   // D
  const float* q = nullptr;                 // [B][D]
  const float* contact_points = nullptr;    // [B][m][3]
  const float* surface_points = nullptr;    // [B][m][3]
  const float* surface_normals = nullptr;   // [B][m][3]
  const float* contact_distance = nullptr;  // [B][m]
  const float* sphere_centres = nullptr;    // [B][S][3]
  const float* sphere_radii = nullptr;      // [S]
  const float* sphere_distance = nullptr;   // [B][S]
  // Row i is pose i % poses (0: row i is pose i), as when an evaluation of several candidates
  // per pose repeats the batch; energies with per-pose state (a Resampling) index by it.
  std::int64_t poses = 0;
};

// Partial derivatives an energy adds into (zeroed by the composer before each energy).
struct DevicePoseBatchGradient {
  float* contact_points = nullptr;    // [B][m][3]
  float* surface_points = nullptr;    // [B][m][3]
  float* surface_normals = nullptr;   // [B][m][3]
  float* contact_distance = nullptr;  // [B][m]
  float* sphere_centres = nullptr;    // [B][S][3]
  float* sphere_distance = nullptr;   // [B][S]
  float* tangent = nullptr;           // [B][T]
};

// Results of N object queries on the device (layouts as SurfacePoint, split by field).
struct DeviceSurfaceQuery {
  float* closest = nullptr;      // [N][3]
  float* normal = nullptr;       // [N][3]
  float* distance = nullptr;     // [N]
  float* dclosest_dx = nullptr;  // [N][9] (written only when derivatives are asked)
  float* dnormal_dx = nullptr;   // [N][9]
};

}  // namespace dexwrench
