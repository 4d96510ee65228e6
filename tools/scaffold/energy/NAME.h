// energy.@NAME@ (see README.md).
#pragma once

#include "dexwrench/energy.h"

class @CLASS@ final : public dexwrench::Energy {
 public:
  explicit @CLASS@(double height) : height_(height) {}
  void prepare(const dexwrench::SynthesisSetup& setup) override;
  void evaluate(const dexwrench::PoseBatch& poses, double* cost, dexwrench::PoseBatchGradient* gradient) const override;

 private:
  double height_;  // the `height` key
};
