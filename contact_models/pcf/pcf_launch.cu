// CUDA launcher of contact.pcf: the shared driver with the PCF kernel.
#include "dexwrench/support_kernel.cuh"
#include "pcf.h"

namespace dexwrench {

bool launch_pcf_cuda(const pcf::Params<float>& params, const SupportArgs<float>& args,
                     void* stream) {
  return launch_support_cuda(PcfKernel<float>{params}, args, static_cast<cudaStream_t>(stream));
}

bool launch_pcf_vjp_cuda(const pcf::Params<float>& params, const SupportVjpArgs<float>& args,
                         void* stream) {
  return launch_support_vjp_cuda(PcfKernel<float>{params}, args, static_cast<cudaStream_t>(stream));
}

}  // namespace dexwrench
