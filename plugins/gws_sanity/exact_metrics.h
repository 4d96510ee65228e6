// Exact metrics of the GWS sanity check (paper Sec. V-A, Tables I-II).
//
// The grasp wrench space W_g = sum_i W_i (L-infinity, Minkowski sum) is compact and
// convex; its support function is h(u) = sum_i max(0, g_i(u)) with g_i the model's
// `face_support`. Everything below is computed from h alone, so it works for any
// contact model, in whatever frame the caller gives the contacts (normalize them
// first to compare with the estimators, whose points live in the normalized frame).
//
//   double rho = exact_ray_length(model, friction, p, n, m, t);      // |t| = 1
//   double rle = relative_length_error(model, friction, p, n, m, w); // (q - 1) / q
//   bool fc = is_force_closure(model, friction, p, n, m);
//   double sp = sparsity(points, N, /*probes=*/1000, /*seed=*/0);    // radians
#pragma once

#include <cstdint>

#include "dexwrench/contact_model.h"

namespace dexwrench {

// How one ray length was solved.
struct RayLengthStats {
  int runs = 0;         // solver runs (the first one plus polishing rounds)
  int evaluations = 0;  // points the solver visited over all runs
  int kinks = 0;        // contacts restricted to their kink manifold while polishing
  int status = 0;       // NLopt result code of the last run
  double first = 0;     // the first run's value, before polishing (>= the result)
};

// rho(t) = max {s : s t in W_g} for a unit direction t [6]; p, n: [m][3].
// Solved as the dual rho(t) = min over u with u.t = 1 of h(u) (an SOCP for PCF) by
// NLopt's SLSQP in epigraph form. Every value returned is h(u) / (u.t) at some u
// with u.t > 0, hence never below the true rho; polishing rounds only lower it.
// Throws Error if t is not a unit vector or no such u was found.
double exact_ray_length(const ContactModel& model, const Friction& f, const double* p,
                        const double* n, int m, const double* dir,
                        RayLengthStats* stats = nullptr);

// The paper's relative length error of one point w [6] (unit 1, tables use 1e-2):
// q = rho(w / |w|) / |w| and error (q - 1) / q = 1 - |w| / rho. Zero on the boundary,
// positive inside, negative outside (-inf if rho = 0). Throws Error for w = 0.
double relative_length_error(const ContactModel& model, const Friction& f, const double* p,
                             const double* n, int m, const double* w);

// Exact force-closure test: the origin is interior to W_g iff rho(+-e_j) > tol for the
// 12 axis directions (then the cross-polytope they span lies in W_g, by convexity;
// otherwise a separating plane makes the ray of some axis direction vanish).
// Our replacement of the paper's check on random 6-simplices of sampled points.
bool is_force_closure(const ContactModel& model, const Friction& f, const double* p,
                      const double* n, int m, double tol = 1e-7);

// The paper's sparsity SP (radians): the mean over `probes` directions r uniform on
// S^5 of the smallest angle between r and w_k / |w_k| over the points [N][6]
// (row-major; zero points are skipped). The probes come from `seed` alone
// (std::mt19937_64 and Box-Muller), the same on every machine. Throws Error if no
// point is nonzero or probes < 1.
double sparsity(const double* points, std::int64_t N, std::int64_t probes, std::uint64_t seed);

}  // namespace dexwrench
