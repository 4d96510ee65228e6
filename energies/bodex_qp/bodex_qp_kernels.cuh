// BODex's bilevel grasp energy, the per-case arithmetic shared by the CPU loop (bodex_qp.cc)
// and the CUDA kernels (bodex_qp_cuda.cu). Both run it in double: the QP's Hessian is
// ill-conditioned (tangential forces carry only the 1e-6 regularization), which float32
// would not resolve. Host-compilable: no CUDA syntax.
//
// One case = one pose and one target wrench t [6]. Unknowns f [3m]: per contact the
// pressure f0 along the inward normal n and two tangential components along the frame
// (a1, a2) of n (BODex's utils_1axis_to_3axes). The QP (BODex qp.py, _init_LCQP_lu):
//
//   min_f  |G f - beta t|^2 + w_p sum_i f0_i^2 + w_t sum_i (f1_i^2 + f2_i^2)
//   s.t.   sin(th_j) f1_i + cos(th_j) f2_i - mu f0_i <= 0,   th_j = 2 pi j / 8   (pyramid)
//          p_min <= f0_i <= p_max                                                (pressure)
//          sum_{i in S_g} f0_i >= lower_g                          (pressure_constraints)
//
// with G f = sum_i [F_i; rho_i x F_i], F_i = f0 n + f1 a1 + f2 a2, rho_i the contact
// position in the torque frame. The cost of a case is the optimal value; its gradient with
// respect to rho and n is the partial derivative at the optimum f* (envelope theorem: the
// constraints do not depend on rho or n, and the strictly convex QP has one minimizer).
#pragma once

#include <cmath>
#include <cstdint>

#include "dexwrench/math.h"
// The contacts' own frame (mean, mean distance) and its chain rule, as the task energy uses them.
#include "../task/task_kernels.cuh"

namespace dexwrench::bodex {

constexpr int kMaxContacts = 5;                // the most fingers of a hand (Shadow)
constexpr int kMaxGroups = 4;                  // pressure-sum constraints
constexpr int kFacets = 8;                     // BODex: num_friction_approx = 8 (hard finger)
constexpr int kMaxVars = 3 * kMaxContacts;     // 18
constexpr int kMaxRows = (kFacets + 2) * kMaxContacts + kMaxGroups;
constexpr int kMaxKkt = 2 * kMaxVars;          // variables + working set (at most n rows)
constexpr int kMaxIterations = 200;            // active-set iterations (a limit never met in the tests)

// What every case of a run shares (trivially copyable: passed to kernels by value).
struct QpParams {
  int m = 0;
  double mu = 0.1;               // BODex miu_coef[0]
  double beta = 0.21;            // scale of the target wrench (BODex's k, see README)
  double pressure_min = 0.01;    // BODex: l = 0.01 on the pressure rows
  double pressure_max = 1.0;     // BODex: h = 1
  double pressure_weight = 0.01; // BODex: Q[press, press] += 0.01
  double tangent_weight = 1e-6;  // strict convexity: one minimizer, a differentiable value
  int groups = 0;
  unsigned group_mask[kMaxGroups] = {0, 0, 0, 0};  // bit i: contact i in the group
  double group_min[kMaxGroups] = {0, 0, 0, 0};
};

// BODex's frame of a normal n [3]: a1 = unit(b - (b.n) n) with b = e_y, or e_z when
// |n_y| > 0.99; a2 = n x a1. `len` is |b - (b.n) n|, `b` the helper axis (for the adjoint).
DW_HD void normal_frame(const double* n, double* a1, double* a2, double* b, double& len) {
  const bool near_y = std::fabs(n[1]) > 0.99;
  b[0] = 0;
  b[1] = near_y ? 0 : 1;
  b[2] = near_y ? 1 : 0;
  const double bn = b[0] * n[0] + b[1] * n[1] + b[2] * n[2];
  double u[3], l2 = 0;
  for (int c = 0; c < 3; ++c) {
    u[c] = b[c] - bn * n[c];
    l2 += u[c] * u[c];
  }
  len = std::sqrt(l2);
  for (int c = 0; c < 3; ++c) a1[c] = u[c] / len;
  a2[0] = n[1] * a1[2] - n[2] * a1[1];
  a2[1] = n[2] * a1[0] - n[0] * a1[2];
  a2[2] = n[0] * a1[1] - n[1] * a1[0];
}

DW_HD void cross3(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

DW_HD double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Solves K z = r in place (s x s, row-major, partial pivoting). False if singular.
DW_HD bool solve_dense(int s, double* K, double* r) {
  for (int col = 0; col < s; ++col) {
    int pivot = col;
    double best = std::fabs(K[col * s + col]);
    for (int row = col + 1; row < s; ++row)
      if (std::fabs(K[row * s + col]) > best) {
        best = std::fabs(K[row * s + col]);
        pivot = row;
      }
    if (!(best > 1e-300)) return false;
    if (pivot != col) {
      for (int k = 0; k < s; ++k) {
        const double tmp = K[col * s + k];
        K[col * s + k] = K[pivot * s + k];
        K[pivot * s + k] = tmp;
      }
      const double tmp = r[col];
      r[col] = r[pivot];
      r[pivot] = tmp;
    }
    const double inv = 1.0 / K[col * s + col];
    for (int row = col + 1; row < s; ++row) {
      const double factor = K[row * s + col] * inv;
      if (factor == 0) continue;
      for (int k = col; k < s; ++k) K[row * s + k] -= factor * K[col * s + k];
      r[row] -= factor * r[col];
    }
  }
  for (int row = s - 1; row >= 0; --row) {
    double v = r[row];
    for (int k = row + 1; k < s; ++k) v -= K[row * s + k] * r[k];
    r[row] = v / K[row * s + row];
  }
  return true;
}

// Primal active-set method (Nocedal & Wright, Algorithm 16.3) for
//   min 1/2 x'Hx + g'x  s.t.  C x <= d      (H [n][n] positive definite, C [nc][n])
// from a feasible x [n]. Returns the iterations used, or -1 when the limit was reached or
// a KKT system was singular (x is then feasible but not optimal).
DW_HD int active_set_qp(int n, const double* H, const double* g, int nc, const double* C, const double* d,
                        double* x) {
  int working[kMaxVars];
  int nw = 0;
  double K[kMaxKkt * kMaxKkt], r[kMaxKkt];
  for (int it = 0; it < kMaxIterations; ++it) {
    const int s = n + nw;
    // KKT of the step p with the working set held: [H C_W'; C_W 0] [p; lambda] = [-(Hx + g); 0].
    for (int i = 0; i < s * s; ++i) K[i] = 0;
    for (int i = 0; i < n; ++i) {
      double gi = g[i];
      for (int j = 0; j < n; ++j) {
        K[i * s + j] = H[i * n + j];
        gi += H[i * n + j] * x[j];
      }
      r[i] = -gi;
    }
    for (int w = 0; w < nw; ++w) {
      for (int j = 0; j < n; ++j) {
        K[(n + w) * s + j] = C[working[w] * n + j];
        K[j * s + n + w] = C[working[w] * n + j];
      }
      r[n + w] = 0;
    }
    if (!solve_dense(s, K, r)) return -1;
    double step = 0, size = 1;
    for (int i = 0; i < n; ++i) {
      step = std::fmax(step, std::fabs(r[i]));
      size = std::fmax(size, std::fabs(x[i]));
    }
    if (step <= 1e-13 * size) {
      // At the minimizer on the working set: optimal when every multiplier is >= 0.
      int drop = -1;
      double lowest = -1e-12;
      for (int w = 0; w < nw; ++w)
        if (r[n + w] < lowest) {
          lowest = r[n + w];
          drop = w;
        }
      if (drop < 0) return it + 1;
      for (int w = drop; w + 1 < nw; ++w) working[w] = working[w + 1];
      --nw;
      continue;
    }
    // Longest step along p that keeps every constraint outside the working set.
    double alpha = 1;
    int blocking = -1;
    for (int row = 0; row < nc; ++row) {
      bool in = false;
      for (int w = 0; w < nw; ++w) in = in || working[w] == row;
      if (in) continue;
      double cp = 0, cx = 0;
      for (int j = 0; j < n; ++j) {
        cp += C[row * n + j] * r[j];
        cx += C[row * n + j] * x[j];
      }
      if (cp <= 1e-300) continue;
      const double a = std::fmax(0.0, (d[row] - cx) / cp);
      if (a < alpha) {
        alpha = a;
        blocking = row;
      }
    }
    for (int j = 0; j < n; ++j) x[j] += alpha * r[j];
    if (blocking >= 0) {
      if (nw >= n) return -1;  // cannot happen with independent rows; a guard
      working[nw++] = blocking;
    }
  }
  return -1;
}

// The constraint rows C f <= d of the QP above, for m contacts (returns their count).
DW_HD int constraint_rows(const QpParams& q, double* C, double* d) {
  const int n = 3 * q.m;
  int rows = 0;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i < q.m; ++i) {
    for (int j = 0; j < kFacets; ++j) {
      double* c = C + rows * n;
      for (int k = 0; k < n; ++k) c[k] = 0;
      const double th = 2 * pi * j / kFacets;
      c[3 * i] = -q.mu;
      c[3 * i + 1] = std::sin(th);
      c[3 * i + 2] = std::cos(th);
      d[rows++] = 0;
    }
    for (int sign = 0; sign < 2; ++sign) {
      double* c = C + rows * n;
      for (int k = 0; k < n; ++k) c[k] = 0;
      c[3 * i] = sign == 0 ? -1.0 : 1.0;
      d[rows++] = sign == 0 ? -q.pressure_min : q.pressure_max;
    }
  }
  for (int g = 0; g < q.groups; ++g) {
    double* c = C + rows * n;
    for (int k = 0; k < n; ++k) c[k] = 0;
    for (int i = 0; i < q.m; ++i)
      if (q.group_mask[g] & (1u << i)) c[3 * i] = -1.0;
    d[rows++] = -q.group_min[g];
  }
  return rows;
}

// One case: contacts rho, n [m][3] (torque frame), target wrench t [6]. Returns the optimal
// value; writes the forces f [3m] and, when g_rho / g_n are non-null, ADDS scale * dvalue/drho
// and scale * dvalue/dn into them [m][3]. `status` gets the active-set result (-1: not solved).
DW_HD double wrench_case(const QpParams& q, const double* rho, const double* n, const double* t, double* f,
                         double scale, double* g_rho, double* g_n, int& status) {
  const int m = q.m, nv = 3 * m;
  // G [6][3m]: column 3i + j is [axis_j; rho_i x axis_j], axes (n, a1, a2) of contact i.
  double G[6 * kMaxVars], axes[kMaxContacts][3][3], b[kMaxContacts][3], len[kMaxContacts];
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 3; ++c) axes[i][0][c] = n[3 * i + c];
    normal_frame(n + 3 * i, axes[i][1], axes[i][2], b[i], len[i]);
    for (int j = 0; j < 3; ++j) {
      double torque[3];
      cross3(rho + 3 * i, axes[i][j], torque);
      for (int c = 0; c < 3; ++c) {
        G[c * nv + 3 * i + j] = axes[i][j][c];
        G[(3 + c) * nv + 3 * i + j] = torque[c];
      }
    }
  }
  // 1/2 f'Hf + g'f with H = 2 (G'G + W), g = -2 beta G't: the objective less beta^2 |t|^2.
  double H[kMaxVars * kMaxVars], g[kMaxVars];
  for (int a = 0; a < nv; ++a) {
    double gt = 0;
    for (int r = 0; r < 6; ++r) gt += G[r * nv + a] * t[r];
    g[a] = -2 * q.beta * gt;
    for (int c = 0; c < nv; ++c) {
      double s = 0;
      for (int r = 0; r < 6; ++r) s += G[r * nv + a] * G[r * nv + c];
      H[a * nv + c] = 2 * s;
    }
    H[a * nv + a] += 2 * (a % 3 == 0 ? q.pressure_weight : q.tangent_weight);
  }
  double C[kMaxRows * kMaxVars], d[kMaxRows];
  const int rows = constraint_rows(q, C, d);
  // Feasible start, no tangential force: each pressure at the least share of the sums it is in
  // (fewer active-set iterations than starting from the maximum; prepare checks that the
  // shares do not exceed pressure_max).
  for (int i = 0; i < m; ++i) {
    double share = q.pressure_min;
    for (int g = 0; g < q.groups; ++g) {
      if (!(q.group_mask[g] & (1u << i))) continue;
      int count = 0;
      for (int k = 0; k < m; ++k) count += (q.group_mask[g] >> k) & 1u;
      share = std::fmax(share, q.group_min[g] / count);
    }
    f[3 * i] = share;
    f[3 * i + 1] = f[3 * i + 2] = 0;
  }
  status = active_set_qp(nv, H, g, rows, C, d, f);

  // Value at f: |r|^2 + regularization, r = G f - beta t.
  double res[6], value = 0;
  for (int r = 0; r < 6; ++r) {
    double s = -q.beta * t[r];
    for (int a = 0; a < nv; ++a) s += G[r * nv + a] * f[a];
    res[r] = s;
    value += s * s;
  }
  for (int a = 0; a < nv; ++a) value += (a % 3 == 0 ? q.pressure_weight : q.tangent_weight) * f[a] * f[a];
  if (!g_rho && !g_n) return value;

  // Partial derivatives at f (envelope theorem). With F_i the contact force:
  // d|r|^2/dF_i = 2 (r_f + r_tau x rho_i), d|r|^2/drho_i = 2 F_i x r_tau.
  for (int i = 0; i < m; ++i) {
    const double* f3 = f + 3 * i;
    double F[3], gF[3], tmp[3];
    for (int c = 0; c < 3; ++c) F[c] = f3[0] * axes[i][0][c] + f3[1] * axes[i][1][c] + f3[2] * axes[i][2][c];
    cross3(res + 3, rho + 3 * i, tmp);
    for (int c = 0; c < 3; ++c) gF[c] = 2 * (res[c] + tmp[c]);
    if (g_rho) {
      cross3(F, res + 3, tmp);
      for (int c = 0; c < 3; ++c) g_rho[3 * i + c] += scale * 2 * tmp[c];
    }
    if (!g_n) continue;
    // F = f0 n + f1 a1(n) + f2 (n x a1(n)):
    //   dF'gF/dn = f0 gF + J_a1' (f1 gF + f2 (gF x n)) + f2 (a1 x gF)
    // with a1 = u/|u|, u = b - (b.n) n: J_a1' h = -((n.Ph) b + (b.n) Ph) / |u|, P = I - a1 a1'.
    const double* nn = axes[i][0];
    const double* a1 = axes[i][1];
    double h[3], gxn[3], a1xg[3];
    cross3(gF, nn, gxn);
    cross3(a1, gF, a1xg);
    for (int c = 0; c < 3; ++c) h[c] = f3[1] * gF[c] + f3[2] * gxn[c];
    const double a1h = dot3(a1, h);
    double Ph[3];
    for (int c = 0; c < 3; ++c) Ph[c] = h[c] - a1h * a1[c];
    const double nPh = dot3(nn, Ph), bn = dot3(b[i], nn);
    for (int c = 0; c < 3; ++c) {
      const double ja1 = -(nPh * b[i][c] + bn * Ph[c]) / len[i];
      g_n[3 * i + c] += scale * (f3[0] * gF[c] + ja1 + f3[2] * a1xg[c]);
    }
  }
  // The regularization does not depend on rho or n.
  return value;
}

// Contact positions p [m][3] in the torque frame: rho = (p - center) / length (BODex: the
// object's centre of gravity and half its OBB diagonal), or with length 0 the contacts' own
// frame (their mean and mean distance to it: our gws.normalize frame).
DW_HD void torque_frame(const double* p, int m, const double* center, double length, double* rho) {
  if (length > 0) {
    for (int i = 0; i < m; ++i)
      for (int c = 0; c < 3; ++c) rho[3 * i + c] = (p[3 * i + c] - center[c]) / length;
    return;
  }
  double mean[3], spread;
  task_terms::normalization_frame(p, m, true, mean, spread);
  task_terms::apply_normalization(mean, spread, p, m, rho);
}

// Adds dE/dp [m][3] into g_p given g_rho = dE/drho [m][3].
DW_HD void torque_frame_vjp(const double* p, int m, double length, const double* g_rho, double* g_p) {
  if (length > 0) {
    for (int i = 0; i < 3 * m; ++i) g_p[i] += g_rho[i] / length;
    return;
  }
  task_terms::add_normalization_vjp(p, m, true, g_rho, g_p);
}

}  // namespace dexwrench::bodex

namespace dexwrench::bodex {

// One evaluation on the device (device pointers; scratch sized in prepare_cuda).
struct CudaArgs {
  QpParams qp;
  std::int64_t batch = 0;  // B
  int wrenches = 0;        // W
  double center[3] = {0, 0, 0};
  double length = 0;       // > 0: rho = (p - center) / length; 0: the contacts' own frame
  bool gradient = false;
  const float* surface_points = nullptr;   // [B][m][3]
  const float* surface_normals = nullptr;  // [B][m][3]
  const double* t = nullptr;               // [W][6] target wrenches
  double* case_cost = nullptr;             // [B][W] scratch
  double* case_g_rho = nullptr;            // [B][W][m][3] scratch
  double* case_g_n = nullptr;              // [B][W][m][3] scratch
  int* case_status = nullptr;              // [B][W] scratch
  float* cost = nullptr;                   // [B], overwritten
  float* grad_p = nullptr;                 // [B][m][3], added (with gradient)
  float* grad_n = nullptr;                 // [B][m][3], added (with gradient)
};

// One thread per (pose, wrench): the QP of the case (bodex_qp_cuda.cu).
void launch_cases(const CudaArgs& args, void* stream);
// One thread per pose: the mean over the wrenches, the chain rule of the torque frame.
void launch_reduce(const CudaArgs& args, void* stream);

}  // namespace dexwrench::bodex
