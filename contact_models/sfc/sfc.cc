#include "sfc.h"

#include <cmath>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/support_loops.h"

namespace dexwrench {

SfcModel::SfcModel(double delta_rad) : delta_(delta_rad) {
  require(std::isfinite(delta_rad) && delta_rad >= 0 && delta_rad < M_PI / 4 + 1e-12,
          "delta_deg: expected a number in [0, 45]");
}

void SfcModel::check(const Friction& friction) const {
  require(std::isfinite(friction.mu) && friction.mu > 0,
          "mu: expected a friction coefficient > 0, got " + std::to_string(friction.mu));
  require(std::isfinite(friction.torsional) && friction.torsional > 0,
          "mu2: the soft contact needs a torsional friction coefficient > 0, got " +
              std::to_string(friction.torsional));
}

template <class T>
sfc::Params<T> SfcModel::params(const Friction& f) const {
  return {T(f.mu), T(f.torsional), T(delta_)};
}

void SfcModel::support(const Friction& f, const SupportArgs<float>& a) const {
  run_support_cpu(SfcKernel<float>{params<float>(f)}, a);
}
void SfcModel::support(const Friction& f, const SupportArgs<double>& a) const {
  run_support_cpu(SfcKernel<double>{params<double>(f)}, a);
}
void SfcModel::support_vjp(const Friction& f, const SupportVjpArgs<float>& a) const {
  run_support_vjp_cpu(SfcKernel<float>{params<float>(f)}, a);
}
void SfcModel::support_vjp(const Friction& f, const SupportVjpArgs<double>& a) const {
  run_support_vjp_cpu(SfcKernel<double>{params<double>(f)}, a);
}

bool SfcModel::support_cuda(const Friction& f, const SupportArgs<float>& device_args,
                            void* stream) const {
  return launch_sfc_cuda(params<float>(f), device_args, stream);
}

bool SfcModel::support_vjp_cuda(const Friction& f, const SupportVjpArgs<float>& device_args,
                            void* stream) const {
  return launch_sfc_vjp_cuda(params<float>(f), device_args, stream);
}

double SfcModel::face_support(const Friction& f, const double* p, const double* n,
                              const double* u, double* grad) const {
  // g(u) = a + R with R = sqrt(mu1^2 |t|^2 + mu2^2 y4^2).
  const double m1 = f.mu * f.mu, m2 = f.torsional * f.torsional;
  const Vec3<double> P = load3(p), N = load3(n), uf = load3(u), ut = load3(u + 3);
  const Vec3<double> z = uf + cross(ut, P);
  const double a = dot(N, z);
  const Vec3<double> t = z - a * N;
  const double y4 = dot(N, ut);
  const double R = std::sqrt(m1 * dot(t, t) + m2 * y4 * y4);
  if (grad) {
    // dg/du_f = n + mu1^2 t / R;  dg/du_tau = p x n + mu1^2 (p x t) / R + mu2^2 y4 n / R.
    // Where R is rounding noise against |z| its direction is meaningless (subgradient 0).
    const double inv = R > 1e-12 * (norm(z) + std::abs(y4)) ? 1.0 / R : 0.0;
    const Vec3<double> gf = N + (m1 * inv) * t;
    store3(grad, gf);
    store3(grad + 3, cross(P, gf) + (m2 * y4 * inv) * N);
  }
  return a + R;
}

#ifndef DEXWRENCH_WITH_CUDA
bool launch_sfc_cuda(const sfc::Params<float>&, const SupportArgs<float>&, void*) { return false; }
bool launch_sfc_vjp_cuda(const sfc::Params<float>&, const SupportVjpArgs<float>&, void*) { return false; }
#endif

}  // namespace dexwrench
