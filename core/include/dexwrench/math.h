// Small vector math shared by CPU and CUDA code (header-only, __host__ __device__).
#pragma once

#include <cmath>

#if defined(__CUDACC__)
#define DW_HD __host__ __device__ __forceinline__
#else
#define DW_HD inline
#endif

namespace dexwrench {

template <class T>
struct Vec3 {
  T x, y, z;
};

template <class T>
DW_HD Vec3<T> operator+(Vec3<T> a, Vec3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T>
DW_HD Vec3<T> operator-(Vec3<T> a, Vec3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T>
DW_HD Vec3<T> operator*(T s, Vec3<T> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T>
DW_HD T dot(Vec3<T> a, Vec3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T>
DW_HD Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
DW_HD T norm(Vec3<T> a) { return std::sqrt(dot(a, a)); }

// Loads / stores from flat arrays [.., 3].
template <class T>
DW_HD Vec3<T> load3(const T* p) { return {p[0], p[1], p[2]}; }
template <class T>
DW_HD void store3(T* p, Vec3<T> v) { p[0] = v.x; p[1] = v.y; p[2] = v.z; }
template <class T>
DW_HD void add3(T* p, Vec3<T> v) { p[0] += v.x; p[1] += v.y; p[2] += v.z; }

// min / max written so that compilers emit vector min / max instructions.
template <class T>
DW_HD T min_of(T a, T b) { return b < a ? b : a; }
template <class T>
DW_HD T max_of(T a, T b) { return a < b ? b : a; }

template <class T>
DW_HD T clamp01(T x) { return x < T(0) ? T(0) : (x > T(1) ? T(1) : x); }

}  // namespace dexwrench
