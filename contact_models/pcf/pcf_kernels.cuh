// Point contact with friction (paper Eq. 1-2, 6-7): the per-contact support mapping
// and its adjoint, shared by the CPU loops (pcf.cc) and the CUDA kernel
// (pcf_launch.cu).
//
// With u = [u_f; u_tau] and G = [n d e; p x n, p x d, p x e], G^T u = [n.z, d.z, e.z]
// for z = u_f + u_tau x p. The result does not depend on the tangent basis: with
// a = n.z, t = z - a n, theta = angle(a, |t|), the cone's force is
//   F = s1 n + s2 mu t/|t|,   wrench = [F; p x F],
// where (s1, s2) is the relaxation profile and alpha = pi/2 + atan(mu).
#pragma once

#include "dexwrench/math.h"
#include "dexwrench/relaxation.h"

namespace dexwrench::pcf {

template <class T>
struct Params {
  T mu, alpha, delta;
};

// Adds one contact's support point s_Wi(u) to w [6].
template <class T>
DW_HD void add_support(const Params<T>& k, Vec3<T> p, Vec3<T> n, const T* u, T* w) {
  const Vec3<T> uf{u[0], u[1], u[2]}, ut{u[3], u[4], u[5]};
  const Vec3<T> z = uf + cross(ut, p);
  const T a = dot(n, z);
  const Vec3<T> t = z - a * n;
  const T b = norm(t);
  const Profile<T> s = relaxation_profile(angle_of(b, a), k.alpha, k.delta);
  // t / |t| without a branch: t vanishes exactly where |t| does.
  const T scale = s.s2 * k.mu / max_of(b, T(1e-30));
  const Vec3<T> F = s.s1 * n + scale * t;
  const Vec3<T> tau = cross(p, F);
  w[0] += F.x; w[1] += F.y; w[2] += F.z;
  w[3] += tau.x; w[4] += tau.y; w[5] += tau.z;
}

// Adjoint of add_support: given gw = dE/dw [6] for this direction, adds dE/dp and
// dE/dn of this contact into gp, gn.
template <class T>
DW_HD void add_support_vjp(const Params<T>& k, Vec3<T> p, Vec3<T> n, const T* u, const T* gw,
                           Vec3<T>& gp, Vec3<T>& gn) {
  // Forward again (cheap) to have every intermediate.
  const Vec3<T> uf{u[0], u[1], u[2]}, ut{u[3], u[4], u[5]};
  const Vec3<T> z = uf + cross(ut, p);
  const T a = dot(n, z);
  const Vec3<T> t = z - a * n;
  const T b = norm(t);
  const T theta = angle_of(b, a);
  const Profile<T> s = relaxation_profile(theta, k.alpha, k.delta);
  const bool has_t = b > T(1e-30);
  const Vec3<T> that = has_t ? (T(1) / b) * t : Vec3<T>{T(0), T(0), T(0)};
  const Vec3<T> F = s.s1 * n + (s.s2 * k.mu) * that;

  // wrench = [F; p x F]
  const Vec3<T> gF{gw[0], gw[1], gw[2]}, gtau{gw[3], gw[4], gw[5]};
  const Vec3<T> gFt = gF + cross(gtau, p);
  gp = gp + cross(F, gtau);
  // F = s1 n + s2 mu that
  gn = gn + s.s1 * gFt;
  const T gs1 = dot(n, gFt);
  const T gs2 = k.mu * dot(that, gFt);
  const Vec3<T> gthat = (s.s2 * k.mu) * gFt;
  Vec3<T> gt = has_t ? (T(1) / b) * (gthat - dot(gthat, that) * that) : Vec3<T>{T(0), T(0), T(0)};
  // theta = angle(a, b)
  const T gtheta = gs1 * s.ds1 + gs2 * s.ds2;
  const T r2 = a * a + b * b;
  const T gb = r2 > T(0) ? gtheta * a / r2 : T(0);
  T ga = r2 > T(0) ? -gtheta * b / r2 : T(0);
  gt = gt + gb * that;
  // t = z - a n
  Vec3<T> gz = gt;
  ga = ga - dot(n, gt);
  gn = gn - a * gt;
  // a = n . z
  gn = gn + ga * z;
  gz = gz + ga * n;
  // z = u_f + u_tau x p
  gp = gp + cross(gz, ut);
}

}  // namespace dexwrench::pcf
