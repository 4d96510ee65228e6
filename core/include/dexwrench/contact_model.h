// Contact models: the friction set F_i of one contact and its support mapping.
//
// For contact i with position p_i and inward unit normal n_i, the wrench set is
// W_i = G_i F_i (paper Eq. 1-2; Appendix Eq. 10-11 for the soft contact). A model
// supplies s_Wi(u) = G_i s_F(G_i^T u) (exact, Eq. 6, or delta-relaxed, Eq. 7) summed
// over contacts, its vector-Jacobian product with respect to p_i and n_i, and the
// exact support value used by the metrics. Everything is batched: B cases of m
// contacts share K directions.
//
// Layouts (row-major, flat):  p, n   [B][m][3]  (already normalized, see gws.h)
//                             u      [6][K]     (structure of arrays)
//                             w, gw  [B][6][K]
#pragma once

#include <cstdint>

namespace dexwrench {

// Friction of a contact: mu (tangential) and, for the soft contact, the torsional
// coefficient (a moment per unit normal force, in the frame the model sees).
struct Friction {
  double mu = 0.5;
  double torsional = 0.0;
};

template <class T>
struct SupportArgs {
  std::int64_t batch = 1;
  int m = 0;
  const T* p = nullptr;  // [B][m][3]
  const T* n = nullptr;  // [B][m][3]
  const T* u = nullptr;  // [6][K]
  std::int64_t K = 0;
  T* w = nullptr;  // [B][6][K], overwritten
};

template <class T>
struct SupportVjpArgs {
  SupportArgs<T> forward;  // forward.w is unused
  const T* gw = nullptr;   // [B][6][K]: dE/dw
  T* gp = nullptr;         // [B][m][3]: dE/dp, overwritten
  T* gn = nullptr;         // [B][m][3]: dE/dn, overwritten
};

class ContactModel {
 public:
  static constexpr const char* kKind = "contact";
  virtual ~ContactModel() = default;

  // Throws Error unless `friction` suits this model (mu > 0, ...).
  virtual void check(const Friction& friction) const = 0;
  // The relaxation angle delta of Eq. 7, radians (0: the exact mapping).
  virtual double delta() const = 0;

  // w = sum_i s_Wi(u_k) for every case and direction, on the CPU (all cores).
  virtual void support(const Friction& f, const SupportArgs<float>& a) const = 0;
  virtual void support(const Friction& f, const SupportArgs<double>& a) const = 0;
  // dE/dp and dE/dn given dE/dw (analytic; zero where s_F is locally constant).
  virtual void support_vjp(const Friction& f, const SupportVjpArgs<float>& a) const = 0;
  virtual void support_vjp(const Friction& f, const SupportVjpArgs<double>& a) const = 0;

  // The same `support` with every pointer on the CUDA device, on `stream`
  // (a cudaStream_t). Returns false when the plugin was built without CUDA.
  virtual bool support_cuda(const Friction& f, const SupportArgs<float>& device_args,
                            void* stream) const = 0;
  // The same `support_vjp` on the device. Returns false when built without CUDA.
  virtual bool support_vjp_cuda(const Friction& f, const SupportVjpArgs<float>& device_args,
                                void* stream) const = 0;

  // Exact support value of one contact's top face: g(u) = max over {f in F, f_1 = 1}
  // of u . G f, so that the support function of W_i is max(0, g(u)). `grad` (may be
  // null) receives dg/du [6]. p, n: one contact [3]; u [6].
  virtual double face_support(const Friction& f, const double* p, const double* n,
                              const double* u, double* grad) const = 0;
};

}  // namespace dexwrench
