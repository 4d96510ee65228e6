// CUDA launcher of contact.sfc: the shared driver with the SFC kernel.
#include "dexwrench/support_kernel.cuh"
#include "sfc.h"

namespace dexwrench {

bool launch_sfc_cuda(const sfc::Params<float>& params, const SupportArgs<float>& args,
                     void* stream) {
  return launch_support_cuda(SfcKernel<float>{params}, args, static_cast<cudaStream_t>(stream));
}

bool launch_sfc_vjp_cuda(const sfc::Params<float>& params, const SupportVjpArgs<float>& args,
                         void* stream) {
  return launch_support_vjp_cuda(SfcKernel<float>{params}, args, static_cast<cudaStream_t>(stream));
}

}  // namespace dexwrench
