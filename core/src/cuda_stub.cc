// The CUDA backend's API in builds without CUDA: nothing is available.
#ifndef DEXWRENCH_WITH_CUDA
#include "dexwrench/cuda.h"
#include "dexwrench/error.h"

namespace dexwrench {

bool cuda_available() { return false; }
std::string cuda_device_description() { return "this dexwrench was built without CUDA"; }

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
