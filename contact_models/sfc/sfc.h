// contact.sfc: the soft finger contact (paper Appendix, Eq. 10-12), with the exact
// support mapping (delta = 0) or the delta-relaxed one (Eq. 7, see sfc_kernels.cuh).
#pragma once

#include "dexwrench/contact_model.h"
#include "sfc_kernels.cuh"

namespace dexwrench {

class SfcModel final : public ContactModel {
 public:
  explicit SfcModel(double delta_rad);

  void check(const Friction& friction) const override;
  double delta() const override { return delta_; }
  void support(const Friction& f, const SupportArgs<float>& a) const override;
  void support(const Friction& f, const SupportArgs<double>& a) const override;
  void support_vjp(const Friction& f, const SupportVjpArgs<float>& a) const override;
  void support_vjp(const Friction& f, const SupportVjpArgs<double>& a) const override;
  bool support_cuda(const Friction& f, const SupportArgs<float>& device_args,
                    void* stream) const override;
  bool support_vjp_cuda(const Friction& f, const SupportVjpArgs<float>& device_args,
                        void* stream) const override;
  double face_support(const Friction& f, const double* p, const double* n, const double* u,
                      double* grad) const override;

  template <class T>
  sfc::Params<T> params(const Friction& f) const;

 private:
  double delta_;
};

// The per-contact kernel handed to the shared CPU and CUDA drivers.
template <class T>
struct SfcKernel {
  sfc::Params<T> params;
  DW_HD void add_support(Vec3<T> p, Vec3<T> n, const T* u, T* w) const {
    sfc::add_support(params, p, n, u, w);
  }
  DW_HD void add_support_vjp(Vec3<T> p, Vec3<T> n, const T* u, const T* gw, Vec3<T>& gp,
                             Vec3<T>& gn) const {
    sfc::add_support_vjp(params, p, n, u, gw, gp, gn);
  }
};

// Launches the CUDA kernel (pcf_launch.cu); false when built without CUDA.
bool launch_sfc_cuda(const sfc::Params<float>& params, const SupportArgs<float>& args, void* stream);
bool launch_sfc_vjp_cuda(const sfc::Params<float>& params, const SupportVjpArgs<float>& args,
                         void* stream);

}  // namespace dexwrench
