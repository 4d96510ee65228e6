#include "exact_metrics.h"

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/gws.h"

namespace dexwrench {
namespace {

using Vec6 = std::array<double, 6>;

double dot6(const double* a, const double* b) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += a[j] * b[j];
  return s;
}

// The dual of one ray length, rho(t) = min over u.t = 1 of h(u), in epigraph form:
// x = (u[6], s[m]), minimize sum s_i subject to u.t = 1, s_i >= 0 and, per contact,
// g_i(u) <= s_i. SLSQP needs smooth constraints, and g_i is not smooth where its
// top face is optimal as a whole (PCF: no tangential part, the whole disk). There
// g_i is linear on a subspace (its "kink manifold"), so a polishing run restricts u
// to that subspace (B u = 0) and replaces g_i by that linear function (s_i >= c.u).
struct RayProblem {
  RayProblem(const ContactModel& model, const Friction& friction, const double* p,
             const double* n, int m, const double* t)
      : model(model), friction(friction), p(p), n(n), m(m), t(t) {}

  const ContactModel& model;
  const Friction& friction;
  const double* p;
  const double* n;
  int m;
  const double* t;

  std::vector<int> smooth;      // contacts constrained by g_i(u) <= s_i
  std::vector<int> linear;      // contacts constrained by s_i >= plane . u instead
  std::vector<Vec6> plane;      // one per entry of `linear`
  std::vector<Vec6> kink_rows;  // u restricted to kink_rows . u = 0

  // Best exact value h(u) / (u.t) seen at any evaluated u, and that u.
  double best = std::numeric_limits<double>::infinity();
  Vec6 best_u{};
  int evaluations = 0;
  bool bad_value = false;        // the model returned a non-finite value
  std::vector<double> g, grads;  // scratch [m], [m][6]

  double face(int i, const double* u, double* grad) const {
    return model.face_support(friction, p + 3 * i, n + 3 * i, u, grad);
  }

  // g_i(u) of every contact, and grads [m][6] when asked.
  void evaluate(const double* u, bool with_grads) {
    g.resize(m);
    grads.resize(6 * m);
    for (int i = 0; i < m; ++i) {
      g[i] = face(i, u, with_grads ? grads.data() + 6 * i : nullptr);
      if (!std::isfinite(g[i])) bad_value = true;
    }
  }

  // Scores u exactly: any u with u.t > 0 bounds rho from above by h(u) / (u.t)
  // (h is positively homogeneous).
  void score(const double* u) {
    const double h = support_function(model, friction, p, n, m, u, nullptr);
    ++evaluations;
    const double ut = dot6(u, t);
    if (!std::isfinite(h)) bad_value = true;
    if (ut > 0 && std::isfinite(h) && h / ut < best) {
      best = h / ut;
      std::copy(u, u + 6, best_u.begin());
    }
  }
};

// sum s_i; also scores every point the solver visits.
double objective(unsigned dim, const double* x, double* grad, void* data) {
  auto* pb = static_cast<RayProblem*>(data);
  pb->score(x);
  double sum = 0;
  for (int i = 0; i < pb->m; ++i) sum += x[6 + i];
  if (grad) {
    std::fill(grad, grad + dim, 0.0);
    std::fill(grad + 6, grad + dim, 1.0);
  }
  return sum;
}

double on_plane(unsigned dim, const double* x, double* grad, void* data) {
  const auto* pb = static_cast<const RayProblem*>(data);
  if (grad) {
    std::fill(grad, grad + dim, 0.0);
    std::copy(pb->t, pb->t + 6, grad);
  }
  return dot6(x, pb->t) - 1.0;
}

// result_k = g_i(u) - s_i for the k-th smooth contact i
void face_constraints(unsigned count, double* result, unsigned dim, const double* x,
                      double* grad, void* data) {
  auto* pb = static_cast<RayProblem*>(data);
  pb->evaluate(x, grad != nullptr);
  for (unsigned k = 0; k < count; ++k) {
    const int i = pb->smooth[k];
    result[k] = pb->g[i] - x[6 + i];
    if (!grad) continue;
    double* row = grad + k * dim;
    std::fill(row, row + dim, 0.0);
    std::copy(pb->grads.begin() + 6 * i, pb->grads.begin() + 6 * i + 6, row);
    row[6 + i] = -1.0;
  }
}

// result_k = plane_k . u - s_i for the k-th linear contact i
void plane_constraints(unsigned count, double* result, unsigned dim, const double* x,
                       double* grad, void* data) {
  const auto* pb = static_cast<const RayProblem*>(data);
  for (unsigned k = 0; k < count; ++k) {
    const int i = pb->linear[k];
    result[k] = dot6(pb->plane[k].data(), x) - x[6 + i];
    if (!grad) continue;
    double* row = grad + k * dim;
    std::fill(row, row + dim, 0.0);
    std::copy(pb->plane[k].begin(), pb->plane[k].end(), row);
    row[6 + i] = -1.0;
  }
}

// result_k = kink_row_k . u
void kink_constraints(unsigned count, double* result, unsigned dim, const double* x,
                      double* grad, void* data) {
  const auto* pb = static_cast<const RayProblem*>(data);
  for (unsigned k = 0; k < count; ++k) {
    result[k] = dot6(pb->kink_rows[k].data(), x);
    if (!grad) continue;
    double* row = grad + k * dim;
    std::fill(row, row + dim, 0.0);
    std::copy(pb->kink_rows[k].begin(), pb->kink_rows[k].end(), row);
  }
}

// One SLSQP run from u0 (rescaled onto u.t = 1, s on its epigraph so the start is
// feasible); returns the NLopt result code.
int run_slsqp(RayProblem& pb, const Vec6& u0, int maxeval) {
  const int m = pb.m;
  const unsigned dim = 6 + m;
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, dim);
  if (!opt) throw Error("exact_ray_length: NLopt could not create the solver");

  // Bounds: s_i >= 0; u is free but kept finite where the infimum is not attained.
  std::vector<double> lower(dim, 0.0), upper(dim, HUGE_VAL);
  std::fill(lower.begin(), lower.begin() + 6, -1e8);
  std::fill(upper.begin(), upper.begin() + 6, 1e8);
  nlopt_set_lower_bounds(opt, lower.data());
  nlopt_set_upper_bounds(opt, upper.data());
  nlopt_set_min_objective(opt, objective, &pb);
  nlopt_add_equality_constraint(opt, on_plane, &pb, 1e-14);
  const std::vector<double> tol(
      std::max({pb.smooth.size(), pb.linear.size(), pb.kink_rows.size(), std::size_t{1}}), 1e-14);
  if (!pb.smooth.empty()) {
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(pb.smooth.size()),
                                     face_constraints, &pb, tol.data());
  }
  if (!pb.linear.empty()) {
    nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(pb.linear.size()),
                                     plane_constraints, &pb, tol.data());
  }
  if (!pb.kink_rows.empty()) {
    nlopt_add_equality_mconstraint(opt, static_cast<unsigned>(pb.kink_rows.size()),
                                   kink_constraints, &pb, tol.data());
  }
  // No ftol: near kinks SLSQP's objective creeps, and an ftol stop there is early.
  nlopt_set_xtol_rel(opt, 1e-12);
  nlopt_set_maxeval(opt, maxeval);

  std::vector<double> x(dim);
  const double scale = 1.0 / dot6(u0.data(), pb.t);
  for (int j = 0; j < 6; ++j) x[j] = u0[j] * scale;
  pb.score(x.data());
  pb.evaluate(x.data(), false);
  for (int i = 0; i < m; ++i) x[6 + i] = std::max(0.0, pb.g[i]);
  for (std::size_t k = 0; k < pb.linear.size(); ++k) {
    const int i = pb.linear[k];
    x[6 + i] = std::max(x[6 + i], dot6(pb.plane[k].data(), x.data()));
  }

  double value = 0;
  const nlopt_result status = nlopt_optimize(opt, x.data(), &value);
  nlopt_destroy(opt);
  return static_cast<int>(status);
}

// Fixed probe directions in R^6: the 12 axis directions and 20 more from a fixed stream.
const std::vector<Vec6>& probe_directions() {
  static const std::vector<Vec6> dirs = [] {
    std::vector<Vec6> d;
    for (int j = 0; j < 12; ++j) {
      Vec6 v{};
      v[j / 2] = (j % 2) ? -1.0 : 1.0;
      d.push_back(v);
    }
    std::mt19937_64 engine(12345);
    for (int k = 0; k < 20; ++k) {
      Vec6 v;
      double len = 0;
      for (double& x : v) {
        x = static_cast<double>(engine() >> 11) * 0x1.0p-53 - 0.5;
        len += x * x;
      }
      for (double& x : v) x /= std::sqrt(len);
      d.push_back(v);
    }
    return d;
  }();
  return dirs;
}

// The gradients of g_i at u + step d for every probe d.
std::vector<Vec6> probe_gradients(const RayProblem& pb, int i, const Vec6& u, double step) {
  std::vector<Vec6> out;
  for (const Vec6& d : probe_directions()) {
    Vec6 v = u, grad;
    for (int j = 0; j < 6; ++j) v[j] += step * d[j];
    pb.face(i, v.data(), grad.data());
    out.push_back(grad);
  }
  return out;
}

// Appends d to the orthonormal rows unless it is (nearly) in their span: its part
// outside the span must exceed `tol` and 1% of its length.
void add_orthonormal(std::vector<Vec6>& rows, Vec6 d, double tol) {
  const double before = std::sqrt(dot6(d.data(), d.data()));
  for (int pass = 0; pass < 2; ++pass) {  // twice: stable in floating point
    for (const Vec6& r : rows) {
      const double c = dot6(d.data(), r.data());
      for (int j = 0; j < 6; ++j) d[j] -= c * r[j];
    }
  }
  const double after = std::sqrt(dot6(d.data(), d.data()));
  if (after <= tol || after <= 1e-2 * before) return;
  for (double& x : d) x /= after;
  rows.push_back(d);
}

// The kink of contact i at u, if any: its gradient c at u and an orthonormal basis of
// the span of the gradient jumps around u (PCF: the wrenches of tangential forces,
// rank 2), normal to the subspace where g_i = c.u. Empty basis: g_i is smooth at u.
struct Kink {
  Vec6 plane{};
  std::vector<Vec6> rows;
};

Kink kink_at(const RayProblem& pb, int i, const Vec6& u) {
  Kink kink;
  Vec6 base;
  pb.face(i, u.data(), base.data());
  const double unorm = std::sqrt(dot6(u.data(), u.data()));
  const double scale = 1.0 + std::sqrt(dot6(base.data(), base.data()));
  // A tiny step changes a smooth gradient by almost nothing, a kinked one by O(1).
  bool jumps = false;
  for (const Vec6& grad : probe_gradients(pb, i, u, 1e-6 * unorm)) {
    double diff = 0;
    for (int j = 0; j < 6; ++j) diff += (grad[j] - base[j]) * (grad[j] - base[j]);
    jumps = jumps || std::sqrt(diff) > 1e-3 * scale;
  }
  if (!jumps) return kink;
  // The plane: the mean of the gradients seen from a wider step (a mean of face points
  // is a face point; the gradient right at the kink is rounding noise).
  const std::vector<Vec6> around = probe_gradients(pb, i, u, 1e-3 * unorm);
  for (const Vec6& grad : around)
    for (int j = 0; j < 6; ++j) kink.plane[j] += grad[j] / around.size();
  // Their deviations from it span the directions normal to the kink manifold.
  for (Vec6 d : around) {
    for (int j = 0; j < 6; ++j) d[j] -= kink.plane[j];
    add_orthonormal(kink.rows, d, 1e-3 * scale);
  }
  return kink;
}

}  // namespace

double exact_ray_length(const ContactModel& model, const Friction& f, const double* p,
                        const double* n, int m, const double* dir, RayLengthStats* stats) {
  // Check the input once.
  check_contacts(p, n, m);
  model.check(f);
  const double len = std::sqrt(dot6(dir, dir));
  require(std::isfinite(len) && std::abs(len - 1.0) < 1e-6,
          "exact_ray_length: expected a unit direction, got length " + std::to_string(len));

  // First run from u = t with every contact smooth: exact wherever every g_i is
  // smooth at the optimum.
  RayProblem pb(model, f, p, n, m, dir);
  for (int i = 0; i < m; ++i) pb.smooth.push_back(i);
  Vec6 start;
  std::copy(dir, dir + 6, start.begin());
  RayLengthStats s;
  s.status = run_slsqp(pb, start, 3000);
  s.runs = 1;
  s.first = pb.best;

  // Polishing: restart from the best u, on the kink manifolds of the contacts that
  // have a kink there (a guess: a wrong one only gives a larger, still valid bound).
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds && pb.best > 0 && std::isfinite(pb.best); ++round) {
    const Vec6 u = pb.best_u;
    pb.smooth.clear();
    pb.linear.clear();
    pb.plane.clear();
    pb.kink_rows.clear();
    for (int i = 0; i < m; ++i) {
      // Only active contacts matter (max(0, g_i) ignores the others); the rows of all
      // restricted contacts together must keep one free direction with u.t = 1.
      Kink kink;
      if (pb.face(i, u.data(), nullptr) > 0) kink = kink_at(pb, i, u);
      std::vector<Vec6> rows = pb.kink_rows;
      for (const Vec6& r : kink.rows) add_orthonormal(rows, r, 1e-6);
      if (kink.rows.empty() || rows.size() > 4) {
        pb.smooth.push_back(i);
        continue;
      }
      pb.linear.push_back(i);
      pb.plane.push_back(kink.plane);
      pb.kink_rows = rows;
      ++s.kinks;
    }
    // Start on the restriction: u projected onto it.
    Vec6 v = u;
    for (const Vec6& r : pb.kink_rows) {
      const double c = dot6(v.data(), r.data());
      for (int j = 0; j < 6; ++j) v[j] -= c * r[j];
    }
    if (!(dot6(v.data(), dir) > 1e-12)) break;
    const double before = pb.best;
    s.status = run_slsqp(pb, v, 3000);
    ++s.runs;
    if (pb.best > before * (1 - 1e-14)) break;
  }
  s.evaluations = pb.evaluations;
  if (stats) *stats = s;

  require(!pb.bad_value, "exact_ray_length: the contact model returned a non-finite support value");
  require(std::isfinite(pb.best),
          "exact_ray_length: the solver found no point with u.t > 0 (NLopt status " +
              std::to_string(s.status) + ")");
  return pb.best;
}

double relative_length_error(const ContactModel& model, const Friction& f, const double* p,
                             const double* n, int m, const double* w) {
  const double len = std::sqrt(dot6(w, w));
  require(std::isfinite(len) && len > 0, "relative_length_error: expected a nonzero finite point");
  double dir[6];
  for (int j = 0; j < 6; ++j) dir[j] = w[j] / len;
  const double rho = exact_ray_length(model, f, p, n, m, dir);
  // (q - 1) / q with q = rho / |w|, i.e. 1 - |w| / rho.
  if (rho <= 0) return -std::numeric_limits<double>::infinity();
  return 1.0 - len / rho;
}

bool is_force_closure(const ContactModel& model, const Friction& f, const double* p,
                      const double* n, int m, double tol) {
  for (int j = 0; j < 12; ++j) {
    double dir[6] = {0, 0, 0, 0, 0, 0};
    dir[j / 2] = (j % 2) ? -1.0 : 1.0;
    if (exact_ray_length(model, f, p, n, m, dir) <= tol) return false;
  }
  return true;
}

double sparsity(const double* points, std::int64_t N, std::int64_t probes, std::uint64_t seed) {
  require(probes >= 1, "sparsity: expected probes >= 1, got " + std::to_string(probes));
  require(N >= 0, "sparsity: expected N >= 0, got " + std::to_string(N));

  // Unit points as float, structure of arrays [6][M], zero points skipped.
  std::vector<std::int64_t> kept;
  kept.reserve(N);
  for (std::int64_t k = 0; k < N; ++k) {
    if (dot6(points + 6 * k, points + 6 * k) > 0) kept.push_back(k);
  }
  const std::int64_t M = static_cast<std::int64_t>(kept.size());
  require(M > 0, "sparsity: every point is zero");
  std::vector<float> unit(6 * static_cast<std::size_t>(M));
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < M; ++k) {
    const double* w = points + 6 * kept[k];
    const double inv = 1.0 / std::sqrt(dot6(w, w));
    for (int j = 0; j < 6; ++j) unit[j * M + k] = static_cast<float>(w[j] * inv);
  }

  // Probe directions: normalized Gaussians from our own Box-Muller on raw 64-bit draws.
  std::mt19937_64 engine(seed);
  auto uniform_open = [&engine] {  // in (0, 1)
    return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
  };
  std::vector<float> probe(6 * static_cast<std::size_t>(probes));
  for (std::int64_t q = 0; q < probes; ++q) {
    double r[6], norm2 = 0;
    do {
      norm2 = 0;
      for (int j = 0; j < 6; j += 2) {
        const double radius = std::sqrt(-2.0 * std::log(uniform_open()));
        const double angle = 2.0 * M_PI * uniform_open();
        r[j] = radius * std::cos(angle);
        r[j + 1] = radius * std::sin(angle);
        norm2 += r[j] * r[j] + r[j + 1] * r[j + 1];
      }
    } while (norm2 < 1e-200);
    const double inv = 1.0 / std::sqrt(norm2);
    for (int j = 0; j < 6; ++j) probe[6 * q + j] = static_cast<float>(r[j] * inv);
  }

  // Largest cosine per probe: blocks of probes over chunks of points that stay in cache.
  constexpr std::int64_t kProbeBlock = 32, kChunk = 4096;
  const std::int64_t blocks = (probes + kProbeBlock - 1) / kProbeBlock;
  std::vector<float> best(probes, -2.0f);
  const float *x0 = unit.data(), *x1 = x0 + M, *x2 = x1 + M, *x3 = x2 + M, *x4 = x3 + M,
              *x5 = x4 + M;
#pragma omp parallel for schedule(dynamic)
  for (std::int64_t b = 0; b < blocks; ++b) {
    const std::int64_t q_end = std::min(probes, (b + 1) * kProbeBlock);
    for (std::int64_t begin = 0; begin < M; begin += kChunk) {
      const std::int64_t end = std::min(M, begin + kChunk);
      for (std::int64_t q = b * kProbeBlock; q < q_end; ++q) {
        const float* r = probe.data() + 6 * q;
        const float r0 = r[0], r1 = r[1], r2 = r[2], r3 = r[3], r4 = r[4], r5 = r[5];
        float top = best[q];
#pragma omp simd reduction(max : top)
        for (std::int64_t k = begin; k < end; ++k) {
          const float c = r0 * x0[k] + r1 * x1[k] + r2 * x2[k] + r3 * x3[k] + r4 * x4[k] + r5 * x5[k];
          top = std::max(top, c);
        }
        best[q] = top;
      }
    }
  }

  // Mean angle, in double at the end only.
  double sum = 0;
  for (std::int64_t q = 0; q < probes; ++q) sum += std::acos(std::clamp(double(best[q]), -1.0, 1.0));
  return sum / static_cast<double>(probes);
}

}  // namespace dexwrench
