// Checks every contact model must pass, shared by the models' own tests:
// gradients against finite differences, the support-mapping properties of the
// paper (Sec. IV-A, Properties 1-4) and CPU/GPU parity.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dexwrench/contact_model.h"
#include "dexwrench/cuda.h"
#include "dexwrench/gws.h"
#include "dexwrench/random.h"
#include "test_util.h"

namespace dexwrench::testing {

// m random contacts on a sphere of radius `radius` around `center`, inward normals.
inline void sphere_contacts(int m, std::uint64_t seed, std::vector<double>& p,
                            std::vector<double>& n, double radius = 0.05) {
  Rng rng(seed);
  p.resize(3 * m);
  n.resize(3 * m);
  for (int i = 0; i < m; ++i) {
    double x[3], len = 0;
    for (double& xi : x) {
      xi = rng.normal();
      len += xi * xi;
    }
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) {
      p[3 * i + c] = radius * x[c] / len + 0.01 * (c + 1);
      n[3 * i + c] = -x[c] / len;
    }
  }
}

// Support points in double precision, [6][K].
inline std::vector<double> support_double(const ContactModel& model, const Friction& f,
                                          const std::vector<double>& p, const std::vector<double>& n,
                                          const std::vector<double>& u, std::int64_t K) {
  std::vector<double> w(6 * K);
  SupportArgs<double> a;
  a.m = static_cast<int>(p.size() / 3);
  a.p = p.data();
  a.n = n.data();
  a.u = u.data();
  a.K = K;
  a.w = w.data();
  model.support(f, a);
  return w;
}

inline std::vector<double> directions_double(std::int64_t K, std::uint64_t seed) {
  const Directions d = sample_directions(K, seed);
  return std::vector<double>(d.values.begin(), d.values.end());
}

// E(p, n) = sum_k g_k . w_k(p, n) with fixed random g: its gradient is exactly the VJP.
inline void expect_vjp_matches_finite_differences(const ContactModel& model, const Friction& f,
                                                  int m, std::uint64_t seed, double tolerance) {
  std::vector<double> p, n;
  sphere_contacts(m, seed, p, n, 1.0);  // normalized-frame scale
  const std::int64_t K = 64;
  const std::vector<double> u = directions_double(K, seed + 1);
  std::vector<double> g(6 * K);
  Rng rng(seed + 2);
  for (double& x : g) x = rng.normal();

  const auto energy = [&](const std::vector<double>& x, std::vector<double>* grad) {
    std::vector<double> px(x.begin(), x.begin() + 3 * m), nx(x.begin() + 3 * m, x.end());
    const std::vector<double> w = support_double(model, f, px, nx, u, K);
    double e = 0;
    for (std::size_t i = 0; i < w.size(); ++i) e += g[i] * w[i];
    if (grad) {
      std::vector<double> gp(3 * m), gn(3 * m);
      SupportVjpArgs<double> v;
      v.forward.m = m;
      v.forward.p = px.data();
      v.forward.n = nx.data();
      v.forward.u = u.data();
      v.forward.K = K;
      v.gw = g.data();
      v.gp = gp.data();
      v.gn = gn.data();
      model.support_vjp(f, v);
      grad->assign(gp.begin(), gp.end());
      grad->insert(grad->end(), gn.begin(), gn.end());
    }
    return e;
  };
  std::vector<double> x = p;
  x.insert(x.end(), n.begin(), n.end());
  const GradientCheck check = check_gradient(energy, x, 1e-7, 1e-2);
  EXPECT_LT(check.max_rel_error, tolerance)
      << "worst component " << check.worst << ": analytic " << check.analytic[check.worst]
      << ", finite differences " << check.numeric[check.worst];
}

// Property 1 (and correctness of the exact mapping): for delta = 0, u_k . w_k equals the
// support function h(u_k) = sum_i max(0, g_i(u_k)), so w_k maximizes u_k over W_g and
// lies on its boundary. For delta > 0 the relaxed point is still in W_g: u . w <= h(u).
inline void expect_support_is_maximal(const ContactModel& model, const Friction& f, int m,
                                      std::uint64_t seed, bool exact) {
  std::vector<double> p, n;
  sphere_contacts(m, seed, p, n, 1.0);
  const std::int64_t K = 2000;
  const std::vector<double> u = directions_double(K, seed + 3);
  const std::vector<double> w = support_double(model, f, p, n, u, K);
  double worst = 0;
  for (std::int64_t k = 0; k < K; ++k) {
    double uk[6], uw = 0, h = 0;
    for (int j = 0; j < 6; ++j) {
      uk[j] = u[j * K + k];
      uw += uk[j] * w[j * K + k];
    }
    for (int i = 0; i < m; ++i) h += std::max(0.0, model.face_support(f, &p[3 * i], &n[3 * i], uk, nullptr));
    if (exact)
      worst = std::max(worst, std::abs(uw - h));
    else
      worst = std::max(worst, uw - h);
  }
  EXPECT_LT(worst, 1e-6);
}

// Property 3: the support of the Minkowski sum is the sum of the contacts' supports.
inline void expect_minkowski_additivity(const ContactModel& model, const Friction& f, int m,
                                        std::uint64_t seed) {
  std::vector<double> p, n;
  sphere_contacts(m, seed, p, n, 1.0);
  const std::int64_t K = 500;
  const std::vector<double> u = directions_double(K, seed + 4);
  const std::vector<double> all = support_double(model, f, p, n, u, K);
  std::vector<double> sum(6 * K, 0.0);
  for (int i = 0; i < m; ++i) {
    const std::vector<double> pi(p.begin() + 3 * i, p.begin() + 3 * i + 3),
        ni(n.begin() + 3 * i, n.begin() + 3 * i + 3);
    const std::vector<double> wi = support_double(model, f, pi, ni, u, K);
    for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += wi[j];
  }
  for (std::size_t j = 0; j < sum.size(); ++j) ASSERT_NEAR(all[j], sum[j], 1e-12);
}

// Property 4 with C = blockdiag(R, R) for a rotation R: rotating the contacts rotates the
// wrench set, and s_{C W}(u) = C s_W(C^T u).
inline void expect_linear_map_property(const ContactModel& model, const Friction& f, int m,
                                       std::uint64_t seed) {
  std::vector<double> p, n;
  sphere_contacts(m, seed, p, n, 1.0);
  const double angle = 0.7, c = std::cos(angle), s = std::sin(angle);
  const double R[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  const auto rotate = [&](const double* x, double* y) {
    for (int r = 0; r < 3; ++r) y[r] = R[3 * r] * x[0] + R[3 * r + 1] * x[1] + R[3 * r + 2] * x[2];
  };
  std::vector<double> pr(3 * m), nr(3 * m);
  for (int i = 0; i < m; ++i) {
    rotate(&p[3 * i], &pr[3 * i]);
    rotate(&n[3 * i], &nr[3 * i]);
  }
  const std::int64_t K = 300;
  const std::vector<double> u = directions_double(K, seed + 5);
  // C^T u: rotate by R^T.
  std::vector<double> ut(6 * K);
  for (std::int64_t k = 0; k < K; ++k)
    for (int half = 0; half < 2; ++half)
      for (int r = 0; r < 3; ++r) {
        double sum = 0;
        for (int q = 0; q < 3; ++q) sum += R[3 * q + r] * u[(3 * half + q) * K + k];
        ut[(3 * half + r) * K + k] = sum;
      }
  const std::vector<double> w_rot = support_double(model, f, pr, nr, u, K);
  const std::vector<double> w = support_double(model, f, p, n, ut, K);
  for (std::int64_t k = 0; k < K; ++k)
    for (int half = 0; half < 2; ++half) {
      double x[3] = {w[(3 * half) * K + k], w[(3 * half + 1) * K + k], w[(3 * half + 2) * K + k]}, y[3];
      rotate(x, y);
      for (int r = 0; r < 3; ++r) ASSERT_NEAR(w_rot[(3 * half + r) * K + k], y[r], 1e-9);
    }
}

// The float CUDA kernel against the double CPU reference on random cases.
inline void expect_cuda_matches_cpu(const ContactModel& model, const Friction& f) {
  if (!cuda_available()) GTEST_SKIP() << cuda_device_description();
  for (int trial = 0; trial < 5; ++trial) {
    const int m = 2 + trial;
    std::vector<double> p, n;
    sphere_contacts(m, 50 + trial, p, n, 1.0);
    const std::int64_t K = 100000;
    const Directions d = sample_directions(K, 60 + trial);
    const std::vector<double> u(d.values.begin(), d.values.end());
    const std::vector<double> ref = support_double(model, f, p, n, u, K);
    std::vector<float> pf(p.begin(), p.end()), nf(n.begin(), n.end()), w(6 * K, NAN);
    CudaGws cuda(d);
    cuda.estimate(model, f, pf.data(), nf.data(), m, w.data());
    double diff2 = 0, ref2 = 0;
    for (std::size_t j = 0; j < ref.size(); ++j) {
      ASSERT_TRUE(std::isfinite(w[j])) << "unwritten output at " << j;
      diff2 += (w[j] - ref[j]) * (w[j] - ref[j]);
      ref2 += ref[j] * ref[j];
    }
    EXPECT_LT(std::sqrt(diff2 / ref2), 1e-5) << "m = " << m;
  }
}

}  // namespace dexwrench::testing
