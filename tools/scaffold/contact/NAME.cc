// contact.@NAME@: a frictionless point contact with unit normal force, W_i = {s (n_i; p_i x n_i) :
// s in [0, 1]}, so s_Wi(u) = g_i if u . g_i > 0 else 0, with g_i = (n_i; p_i x n_i).
// Replace the two templates below with your friction set; `ctest` checks them.
#include "@NAME@.h"

#include <cstdint>

#include "dexwrench/error.h"

namespace {

// g = (n; p x n) of one contact.
template <class T>
void wrench_of(const T* p, const T* n, T* g) {
  g[0] = n[0], g[1] = n[1], g[2] = n[2];
  g[3] = p[1] * n[2] - p[2] * n[1];
  g[4] = p[2] * n[0] - p[0] * n[2];
  g[5] = p[0] * n[1] - p[1] * n[0];
}

// w[b][:, k] = sum_i s_Wi(u_k), overwritten.
template <class T>
void support_of(const dexwrench::SupportArgs<T>& a) {
  for (std::int64_t b = 0; b < a.batch; ++b)
    for (std::int64_t k = 0; k < a.K; ++k) {
      T sum[6] = {0, 0, 0, 0, 0, 0};
      for (int i = 0; i < a.m; ++i) {
        T g[6], dot = 0;
        wrench_of(a.p + 3 * (b * a.m + i), a.n + 3 * (b * a.m + i), g);
        for (int r = 0; r < 6; ++r) dot += a.u[r * a.K + k] * g[r];
        if (dot > 0)
          for (int r = 0; r < 6; ++r) sum[r] += g[r];
      }
      for (int r = 0; r < 6; ++r) a.w[(b * 6 + r) * a.K + k] = sum[r];
    }
}

// gp, gn from gw: d(p x n)/dp^T t = n x t, d(p x n)/dn^T t = t x p, over the active directions.
template <class T>
void support_vjp_of(const dexwrench::SupportVjpArgs<T>& v) {
  const dexwrench::SupportArgs<T>& a = v.forward;
  for (std::int64_t b = 0; b < a.batch; ++b)
    for (int i = 0; i < a.m; ++i) {
      const T* p = a.p + 3 * (b * a.m + i);
      const T* n = a.n + 3 * (b * a.m + i);
      T g[6], f[3] = {0, 0, 0}, t[3] = {0, 0, 0};  // sums of gw's force and torque parts
      wrench_of(p, n, g);
      for (std::int64_t k = 0; k < a.K; ++k) {
        T dot = 0;
        for (int r = 0; r < 6; ++r) dot += a.u[r * a.K + k] * g[r];
        if (dot <= 0) continue;
        for (int r = 0; r < 3; ++r) f[r] += v.gw[(b * 6 + r) * a.K + k], t[r] += v.gw[(b * 6 + 3 + r) * a.K + k];
      }
      T* gp = v.gp + 3 * (b * a.m + i);
      T* gn = v.gn + 3 * (b * a.m + i);
      gp[0] = n[1] * t[2] - n[2] * t[1], gp[1] = n[2] * t[0] - n[0] * t[2], gp[2] = n[0] * t[1] - n[1] * t[0];
      gn[0] = f[0] + t[1] * p[2] - t[2] * p[1];
      gn[1] = f[1] + t[2] * p[0] - t[0] * p[2];
      gn[2] = f[2] + t[0] * p[1] - t[1] * p[0];
    }
}

}  // namespace

void @CLASS@::check(const dexwrench::Friction& friction) const {
  dexwrench::require(friction.mu >= 0, "mu: expected a friction coefficient >= 0 (contact.@NAME@ ignores it), got " +
                                           std::to_string(friction.mu));
}

void @CLASS@::support(const dexwrench::Friction&, const dexwrench::SupportArgs<float>& a) const { support_of(a); }
void @CLASS@::support(const dexwrench::Friction&, const dexwrench::SupportArgs<double>& a) const { support_of(a); }
void @CLASS@::support_vjp(const dexwrench::Friction&, const dexwrench::SupportVjpArgs<float>& v) const {
  support_vjp_of(v);
}
void @CLASS@::support_vjp(const dexwrench::Friction&, const dexwrench::SupportVjpArgs<double>& v) const {
  support_vjp_of(v);
}

// The top face of W_i is the single point g: g(u) = u . g, dg/du = g.
double @CLASS@::face_support(const dexwrench::Friction&, const double* p, const double* n, const double* u,
                             double* grad) const {
  double g[6], value = 0;
  wrench_of(p, n, g);
  for (int r = 0; r < 6; ++r) value += u[r] * g[r];
  if (grad)
    for (int r = 0; r < 6; ++r) grad[r] = g[r];
  return value;
}
