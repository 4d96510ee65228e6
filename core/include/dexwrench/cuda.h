// The CUDA backend of the GWS estimator: directions and samples stay on the device.
// Builds without CUDA provide the same API; `cuda_available()` is then false and
// every other call throws Error.
#pragma once

#include <memory>
#include <string>

#include "dexwrench/contact_model.h"
#include "dexwrench/gws.h"

namespace dexwrench {

// True when this build has CUDA and a device is present.
bool cuda_available();
// "NVIDIA H100 80GB HBM3" or why there is none.
std::string cuda_device_description();
// Devices present (0 without CUDA), and the one this thread's later CUDA work uses
// (one GPU per process of a job spread over several: its rank modulo the count).
int cuda_device_count();
void cuda_use_device(int index);

// Device buffers for one set of directions and B x K support points.
class CudaGws {
 public:
  CudaGws(const Directions& u, std::int64_t max_batch = 1);
  ~CudaGws();
  CudaGws(const CudaGws&) = delete;
  CudaGws& operator=(const CudaGws&) = delete;

  // One case: w (host, [6][K]) for normalized contacts p, n [m][3].
  void estimate(const ContactModel& model, const Friction& friction, const float* p,
                const float* n, int m, float* w_host);
  // Median device time of the support kernel alone over `repeats` launches, in ms
  // (contacts and directions already on the device; nothing copied back).
  double time_support_ms(const ContactModel& model, const Friction& friction, const float* p,
                         const float* n, int m, int repeats);

 struct Impl;  // device buffers and stream (public so launch helpers can see it)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dexwrench
