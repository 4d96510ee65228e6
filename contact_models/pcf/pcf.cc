#include "pcf.h"

#include <cmath>
#include <string>

#include "dexwrench/error.h"
#include "dexwrench/support_loops.h"

namespace dexwrench {

PcfModel::PcfModel(double delta_rad) : delta_(delta_rad) {
  require(std::isfinite(delta_rad) && delta_rad >= 0 && delta_rad < M_PI / 4 + 1e-12,
          "delta_deg: expected a number in [0, 45]");
}

void PcfModel::check(const Friction& friction) const {
  require(std::isfinite(friction.mu) && friction.mu > 0,
          "mu: expected a friction coefficient > 0, got " + std::to_string(friction.mu));
}

template <class T>
pcf::Params<T> PcfModel::params(const Friction& f) const {
  // alpha = pi/2 + atan(mu), with the same arctangent the soft contact uses.
  return {T(f.mu), T(M_PI / 2 + angle_of(f.mu, 1.0)), T(delta_)};
}

void PcfModel::support(const Friction& f, const SupportArgs<float>& a) const {
  run_support_cpu(PcfKernel<float>{params<float>(f)}, a);
}
void PcfModel::support(const Friction& f, const SupportArgs<double>& a) const {
  run_support_cpu(PcfKernel<double>{params<double>(f)}, a);
}
void PcfModel::support_vjp(const Friction& f, const SupportVjpArgs<float>& a) const {
  run_support_vjp_cpu(PcfKernel<float>{params<float>(f)}, a);
}
void PcfModel::support_vjp(const Friction& f, const SupportVjpArgs<double>& a) const {
  run_support_vjp_cpu(PcfKernel<double>{params<double>(f)}, a);
}

bool PcfModel::support_cuda(const Friction& f, const SupportArgs<float>& device_args,
                            void* stream) const {
  return launch_pcf_cuda(params<float>(f), device_args, stream);
}

bool PcfModel::support_vjp_cuda(const Friction& f, const SupportVjpArgs<float>& device_args,
                            void* stream) const {
  return launch_pcf_vjp_cuda(params<float>(f), device_args, stream);
}

double PcfModel::face_support(const Friction& f, const double* p, const double* n,
                              const double* u, double* grad) const {
  // g(u) = a + mu |t| with z = u_f + u_tau x p, a = n.z, t = z - a n.
  const Vec3<double> P = load3(p), N = load3(n), uf = load3(u), ut = load3(u + 3);
  const Vec3<double> z = uf + cross(ut, P);
  const double a = dot(N, z);
  const Vec3<double> t = z - a * N;
  const double b = norm(t);
  if (grad) {
    // dg/du = [n + mu that; p x n + mu p x that]. Where t is rounding noise (|t| tiny
    // against |z|) its direction is meaningless: take that = 0, a valid subgradient.
    const Vec3<double> that = b > 1e-12 * norm(z) ? (1.0 / b) * t : Vec3<double>{0, 0, 0};
    const Vec3<double> gf = N + f.mu * that;
    store3(grad, gf);
    store3(grad + 3, cross(P, gf));
  }
  return a + f.mu * b;
}

#ifndef DEXWRENCH_WITH_CUDA
bool launch_pcf_cuda(const pcf::Params<float>&, const SupportArgs<float>&, void*) { return false; }
bool launch_pcf_vjp_cuda(const pcf::Params<float>&, const SupportVjpArgs<float>&, void*) { return false; }
#endif

}  // namespace dexwrench
