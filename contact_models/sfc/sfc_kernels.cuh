// Soft finger contact (paper Appendix, Eq. 10-12): the per-contact support mapping
// and its adjoint, shared by the CPU loops (sfc.cc) and the CUDA kernel.
//
// The force set is {f in R^4 : 0 <= f1, (f2^2 + f3^2)/mu1^2 + f4^2/mu2^2 <= f1^2},
// f4 a moment about the normal, and G = [n d e 0; p x n, p x d, p x e, n]. With
// z = u_f + u_tau x p, a = n.z, t = z - a n (tangential part, basis-free) and
// y4 = n.u_tau, the top-face maximizer (Eq. 12) is
//   v = (1, mu1^2 t / R, mu2^2 y4 / R),   R = sqrt(mu1^2 |t|^2 + mu2^2 y4^2).
// The paper leaves the relaxation of the soft contact open; we use Eq. 7 with
// theta = angle between c and y = G^T u in R^4 (q = sqrt(|t|^2 + y4^2) off-axis),
// and alpha = pi/2 + atan(R / q), the angle at which the support value a + R
// reaches 0 along y's own tangential direction. With y4 = 0 this is exactly PCF.
#pragma once

#include "dexwrench/math.h"
#include "dexwrench/relaxation.h"

namespace dexwrench::sfc {

template <class T>
struct Params {
  T mu1, mu2, delta;
};

constexpr double kHalfPi = 1.5707963267948966;

// Adds one contact's support point s_Wi(u) to w [6].
template <class T>
DW_HD void add_support(const Params<T>& k, Vec3<T> p, Vec3<T> n, const T* u, T* w) {
  const Vec3<T> uf{u[0], u[1], u[2]}, ut{u[3], u[4], u[5]};
  const Vec3<T> z = uf + cross(ut, p);
  const T a = dot(n, z);
  const Vec3<T> t = z - a * n;
  const T y4 = dot(n, ut);
  const T bt2 = dot(t, t);
  const T q = std::sqrt(bt2 + y4 * y4);
  const T R = std::sqrt(k.mu1 * k.mu1 * bt2 + k.mu2 * k.mu2 * y4 * y4);
  const T alpha = T(kHalfPi) + angle_of(R, q);
  const Profile<T> s = relaxation_profile(angle_of(q, a), alpha, k.delta);
  const T inv_R = T(1) / max_of(R, T(1e-30));
  const Vec3<T> F = s.s1 * n + (s.s2 * k.mu1 * k.mu1 * inv_R) * t;
  const T f4 = s.s2 * k.mu2 * k.mu2 * y4 * inv_R;
  const Vec3<T> tau = cross(p, F) + f4 * n;
  w[0] += F.x; w[1] += F.y; w[2] += F.z;
  w[3] += tau.x; w[4] += tau.y; w[5] += tau.z;
}

// Adjoint of add_support: adds dE/dp, dE/dn of this contact given gw = dE/dw [6].
template <class T>
DW_HD void add_support_vjp(const Params<T>& k, Vec3<T> p, Vec3<T> n, const T* u, const T* gw,
                           Vec3<T>& gp, Vec3<T>& gn) {
  // Forward again to have every intermediate.
  const T m1 = k.mu1 * k.mu1, m2 = k.mu2 * k.mu2;
  const Vec3<T> uf{u[0], u[1], u[2]}, ut{u[3], u[4], u[5]};
  const Vec3<T> z = uf + cross(ut, p);
  const T a = dot(n, z);
  const Vec3<T> t = z - a * n;
  const T y4 = dot(n, ut);
  const T bt = norm(t);
  const T q = std::sqrt(bt * bt + y4 * y4);
  const T R = std::sqrt(m1 * bt * bt + m2 * y4 * y4);
  const T alpha = T(kHalfPi) + angle_of(R, q);
  const T theta = angle_of(q, a);
  const Profile<T> s = relaxation_profile(theta, alpha, k.delta);
  const bool has_R = R > T(1e-30);
  const T inv_R = has_R ? T(1) / R : T(0);
  const T c2 = s.s2 * m1 * inv_R, c4 = s.s2 * m2 * inv_R;
  const Vec3<T> F = s.s1 * n + c2 * t;
  const T f4 = c4 * y4;

  // wrench = [F; p x F + f4 n]
  const Vec3<T> gF{gw[0], gw[1], gw[2]}, gtau{gw[3], gw[4], gw[5]};
  gp = gp + cross(F, gtau);
  const Vec3<T> gFt = gF + cross(gtau, p);
  gn = gn + f4 * gtau;
  const T gf4 = dot(n, gtau);
  // F = s1 n + c2 t,  f4 = c4 y4
  gn = gn + s.s1 * gFt;
  const T gs1 = dot(n, gFt);
  Vec3<T> gt = c2 * gFt;
  const T gc2 = dot(t, gFt), gc4 = y4 * gf4;
  T gy4 = c4 * gf4;
  // c2 = s2 mu1^2 / R, c4 = s2 mu2^2 / R
  const T gs2 = (m1 * gc2 + m2 * gc4) * inv_R;
  T gR = -(c2 * gc2 + c4 * gc4) * inv_R;
  // (s1, s2) = profile(theta, alpha)
  const T gtheta = gs1 * s.ds1 + gs2 * s.ds2;
  const T galpha = gs1 * s.ds1_dalpha + gs2 * s.ds2_dalpha;
  // alpha = pi/2 + atan2(R, q),  theta = atan2(q, a)
  T gq = T(0), ga = T(0);
  const T rq2 = R * R + q * q, aq2 = a * a + q * q;
  if (rq2 > T(0)) {
    gR = gR + galpha * q / rq2;
    gq = gq - galpha * R / rq2;
  }
  if (aq2 > T(0)) {
    gq = gq + gtheta * a / aq2;
    ga = ga - gtheta * q / aq2;
  }
  // q = sqrt(bt^2 + y4^2),  R = sqrt(mu1^2 bt^2 + mu2^2 y4^2)
  T gbt = T(0);
  if (q > T(0)) {
    gbt = gbt + gq * bt / q;
    gy4 = gy4 + gq * y4 / q;
  }
  gbt = gbt + gR * m1 * bt * inv_R;
  gy4 = gy4 + gR * m2 * y4 * inv_R;
  // bt = |t|,  y4 = n . u_tau
  if (bt > T(0)) gt = gt + (gbt / bt) * t;
  gn = gn + gy4 * ut;
  // t = z - a n,  a = n . z,  z = u_f + u_tau x p
  Vec3<T> gz = gt;
  ga = ga - dot(n, gt);
  gn = gn - a * gt;
  gn = gn + ga * z;
  gz = gz + ga * n;
  gp = gp + cross(gz, ut);
}

}  // namespace dexwrench::sfc
