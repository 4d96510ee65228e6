// gws.sampled: this project's estimator (paper Sec. IV-A) as a GwsMethod, so that
// experiments compare it with other methods by name.
#pragma once

#include <memory>
#include <string>

#include "dexwrench/contact_model.h"
#include "dexwrench/cuda.h"
#include "dexwrench/gws.h"
#include "dexwrench/gws_method.h"

namespace dexwrench {

class SampledGws final : public GwsMethod {
 public:
  SampledGws(std::unique_ptr<ContactModel> model, std::int64_t samples, std::uint64_t seed,
             bool normalize, bool cuda);
  std::string label() const override;
  BoundaryEstimate estimate(const double* p, const double* n, int m,
                            const Friction& friction) const override;

 private:
  std::unique_ptr<ContactModel> model_;
  Directions directions_;
  bool normalize_, cuda_;
  std::unique_ptr<CudaGws> device_;  // device buffers, kept across cases
};

}  // namespace dexwrench
