// Building blocks of the contact support mappings shared by every contact model and
// by both backends (header-only, __host__ __device__).
//
// A contact model maps y = G^T u to s_F(y) = s1 * c + s2 * (v - c), where c is the
// unit normal force, v the rim point of the cone in the plane of c and y, and theta
// the angle between c and y. The exact mapping (Eq. 6) has s1 = [theta < alpha],
// s2 = s1; the delta relaxation (Eq. 7) interpolates linearly in theta near both
// ends, and never near the origin:
//   theta < delta:                  s1 = 1,                s2 = theta / delta
//   delta <= theta <= alpha-delta:  s1 = 1,                s2 = 1
//   alpha-delta < theta < alpha:    s1 = (alpha-theta)/delta, s2 = s1
//   theta >= alpha:                 s1 = 0,                s2 = 0
#pragma once

#include "dexwrench/math.h"

namespace dexwrench {

template <class T>
struct Profile {
  T s1, s2;          // weights of c and of (v - c)
  T ds1, ds2;        // derivatives with respect to theta
  T ds1_dalpha, ds2_dalpha;  // derivatives with respect to alpha
};

// Arithmetic only (no branches, comparisons become 0/1 factors), so that CPU loops
// over directions vectorize.
template <class T>
DW_HD Profile<T> relaxation_profile(T theta, T alpha, T delta) {
  const T exact = T(delta <= T(0));
  const T inv = T(1) / (delta > T(0) ? delta : T(1));
  const T x = (alpha - theta) * inv;
  const T falling = (T(1) - exact) * T(x > T(0)) * T(x < T(1));
  const T s1_relaxed = min_of(max_of(x, T(0)), T(1));
  const T rising = (T(1) - exact) * T(theta < delta);
  const T r = rising * theta * inv + (T(1) - rising);
  Profile<T> p;
  p.s1 = exact * T(theta < alpha) + (T(1) - exact) * s1_relaxed;
  p.ds1 = -falling * inv;
  p.ds1_dalpha = falling * inv;
  p.s2 = p.s1 * r;
  p.ds2 = p.ds1 * r + p.s1 * rising * inv;
  p.ds2_dalpha = p.ds1_dalpha * r;
  return p;
}

// atan(x) for x in [0, 1]: Abramowitz & Stegun 4.4.49, |error| <= 2e-8. Branch-free,
// so CPU loops vectorize and the GPU runs the very same arithmetic.
template <class T>
DW_HD T atan_unit(T x) {
  const T x2 = x * x;
  T p = T(-0.0040540580);
  p = p * x2 + T(0.0218612288);
  p = p * x2 + T(-0.0559098861);
  p = p * x2 + T(0.0964200441);
  p = p * x2 + T(-0.1390853351);
  p = p * x2 + T(0.1994653599);
  p = p * x2 + T(-0.3332985605);
  p = p * x2 + T(0.9999993329);
  return p * x;
}

// The angle in [0, pi] of the vector (x, y) with y >= 0 (arithmetic only).
template <class T>
DW_HD T angle_of(T y, T x) {
  const T ax = x < T(0) ? -x : x;
  const T hi = max_of(ax, y), lo = min_of(ax, y);
  T a = atan_unit(lo / max_of(hi, T(1e-30)));  // 0 when both vanish
  a = a + T(y > ax) * (T(1.5707963267948966) - T(2) * a);
  return a + T(x < T(0)) * (T(3.141592653589793) - T(2) * a);
}

}  // namespace dexwrench
