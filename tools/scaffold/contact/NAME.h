// contact.@NAME@ (see README.md).
#pragma once

#include "dexwrench/contact_model.h"

class @CLASS@ final : public dexwrench::ContactModel {
 public:
  void check(const dexwrench::Friction& friction) const override;
  double delta() const override { return 0; }  // an exact mapping
  void support(const dexwrench::Friction& f, const dexwrench::SupportArgs<float>& a) const override;
  void support(const dexwrench::Friction& f, const dexwrench::SupportArgs<double>& a) const override;
  void support_vjp(const dexwrench::Friction& f, const dexwrench::SupportVjpArgs<float>& a) const override;
  void support_vjp(const dexwrench::Friction& f, const dexwrench::SupportVjpArgs<double>& a) const override;
  // No CUDA twin: the task energy and the GWS estimator then run on the CPU.
  bool support_cuda(const dexwrench::Friction&, const dexwrench::SupportArgs<float>&, void*) const override {
    return false;
  }
  bool support_vjp_cuda(const dexwrench::Friction&, const dexwrench::SupportVjpArgs<float>&, void*) const override {
    return false;
  }
  double face_support(const dexwrench::Friction& f, const double* p, const double* n, const double* u,
                      double* grad) const override;
};
