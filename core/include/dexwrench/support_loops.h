// CPU drivers of the batched support mapping, shared by the contact models: they
// run a model's per-contact kernel over every case, direction and contact on all
// cores. A kernel is an object with
//   void add_support(Vec3<T> p, Vec3<T> n, const T* u, T* w) const;
//   void add_support_vjp(Vec3<T> p, Vec3<T> n, const T* u, const T* gw,
//                        Vec3<T>& gp, Vec3<T>& gn) const;
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "dexwrench/contact_model.h"
#include "dexwrench/math.h"

namespace dexwrench {

namespace detail {

// One contact added into `count` directions. Separate restrict pointers per row
// tell the compiler the six rows never overlap, so the loop vectorizes.
template <class T, class Kernel>
void add_contact_rows(const Kernel& kernel, Vec3<T> p, Vec3<T> n, std::int64_t count,
                      const T* __restrict__ u0, const T* __restrict__ u1, const T* __restrict__ u2,
                      const T* __restrict__ u3, const T* __restrict__ u4, const T* __restrict__ u5,
                      T* __restrict__ w0, T* __restrict__ w1, T* __restrict__ w2,
                      T* __restrict__ w3, T* __restrict__ w4, T* __restrict__ w5) {
  for (std::int64_t k = 0; k < count; ++k) {
    const T u[6] = {u0[k], u1[k], u2[k], u3[k], u4[k], u5[k]};
    T w[6] = {w0[k], w1[k], w2[k], w3[k], w4[k], w5[k]};
    kernel.add_support(p, n, u, w);
    w0[k] = w[0]; w1[k] = w[1]; w2[k] = w[2]; w3[k] = w[3]; w4[k] = w[4]; w5[k] = w[5];
  }
}

}  // namespace detail

// w[b][:, k] = sum_i s_Wi(u_k) for all cases b and directions k. Contacts outer,
// directions inner: the inner loop vectorizes, and a block of w stays in L1 while
// the contacts add into it.
template <class T, class Kernel>
void run_support_cpu(const Kernel& kernel, const SupportArgs<T>& a) {
  const std::int64_t K = a.K;
  constexpr std::int64_t kBlock = 512;
  const std::int64_t blocks = (K + kBlock - 1) / kBlock;
  // Small problems run on the calling thread: waking the team costs more than they do.
  const bool parallel = a.batch * K * a.m > 50000;
#pragma omp parallel for collapse(2) schedule(static) if (parallel)
  for (std::int64_t b = 0; b < a.batch; ++b) {
    for (std::int64_t block = 0; block < blocks; ++block) {
      const T* p = a.p + 3 * a.m * b;
      const T* n = a.n + 3 * a.m * b;
      const std::int64_t begin = block * kBlock, count = std::min(K, begin + kBlock) - begin;
      const T* u = a.u + begin;
      T* w = a.w + 6 * K * b + begin;
      for (int j = 0; j < 6; ++j) std::fill(w + j * K, w + j * K + count, T(0));
      for (int i = 0; i < a.m; ++i)
        detail::add_contact_rows(kernel, load3(p + 3 * i), load3(n + 3 * i), count, u, u + K,
                                 u + 2 * K, u + 3 * K, u + 4 * K, u + 5 * K, w, w + K, w + 2 * K,
                                 w + 3 * K, w + 4 * K, w + 5 * K);
    }
  }
}

// gp, gn [B][m][3] = sum_k (dw_k/dp, dw_k/dn)^T gw_k, accumulated in double per thread.
template <class T, class Kernel>
void run_support_vjp_cpu(const Kernel& kernel, const SupportVjpArgs<T>& v) {
  const SupportArgs<T>& a = v.forward;
  const std::int64_t K = a.K;
  const int m = a.m;
  std::vector<double> gp(3 * m * a.batch, 0.0), gn(3 * m * a.batch, 0.0);
#pragma omp parallel if (a.batch * K * m > 20000)
  {
    std::vector<double> my_gp(gp.size(), 0.0), my_gn(gn.size(), 0.0);
#pragma omp for collapse(2) schedule(static)
    for (std::int64_t b = 0; b < a.batch; ++b) {
      for (std::int64_t k = 0; k < K; ++k) {
        const T* p = a.p + 3 * m * b;
        const T* n = a.n + 3 * m * b;
        T u[6], g[6];
        for (int j = 0; j < 6; ++j) {
          u[j] = a.u[j * K + k];
          g[j] = v.gw[6 * K * b + j * K + k];
        }
        for (int i = 0; i < m; ++i) {
          Vec3<T> dp{T(0), T(0), T(0)}, dn{T(0), T(0), T(0)};
          kernel.add_support_vjp(load3(p + 3 * i), load3(n + 3 * i), u, g, dp, dn);
          double* op = &my_gp[3 * (m * b + i)];
          double* on = &my_gn[3 * (m * b + i)];
          op[0] += dp.x; op[1] += dp.y; op[2] += dp.z;
          on[0] += dn.x; on[1] += dn.y; on[2] += dn.z;
        }
      }
    }
#pragma omp critical
    for (std::size_t i = 0; i < gp.size(); ++i) {
      gp[i] += my_gp[i];
      gn[i] += my_gn[i];
    }
  }
  for (std::size_t i = 0; i < gp.size(); ++i) {
    v.gp[i] = static_cast<T>(gp[i]);
    v.gn[i] = static_cast<T>(gn[i]);
  }
}

}  // namespace dexwrench
