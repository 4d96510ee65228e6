// The task wrench space and the task energies (paper Sec. IV-B).
//
// The TWS is a hyperspherical sector W_t(w_t, gamma) = {t : |t| = 1, angle(t, w_t) <= gamma}
// (Eq. 8); gamma = pi is the whole sphere (force closure). Its support mapping is
// closed-form. The task energy compares, for each direction u_k, the TWS support
// point with the GWS support point:
//   cosine (Eq. 9):     E_t = -sum_k cos(angle(s_Wt(u_k), s_W(u_k)))
//   L2 (Ablation 1):    E_t =  sum_k |s_Wt(u_k) - s_W(u_k)|^2
#pragma once

#include <cstdint>
#include <vector>

#include "dexwrench/gws.h"

namespace dexwrench {

struct TaskWrenchSpace {
  double w[6] = {0, 0, 0, 0, 0, 1};  // unit
  double gamma = 3.141592653589793;  // radians, in [0, pi]
};

// Validates and normalizes: `w` must be 6 finite numbers, not all zero; gamma_deg in [0, 180].
TaskWrenchSpace make_tws(const std::vector<double>& w, double gamma_deg);

// s_Wt(u) for one direction u [6] (any length > 0) into out [6].
void tws_support(const TaskWrenchSpace& tws, const double* u, double* out);
// s_Wt(u_k) for all directions: [6][K].
std::vector<double> tws_support_all(const TaskWrenchSpace& tws, const Directions& u);

enum class TaskDistance { kCosine, kL2 };

// Task energy of one case of m contacts (p, n [m][3], object frame), in double
// precision, with analytic gradients dE/dp, dE/dn [m][3] when gp, gn are non-null.
// `tws_points` is tws_support_all(tws, u).
double task_energy(const ContactModel& model, const Friction& friction, const Directions& u,
                   const std::vector<double>& tws_points, TaskDistance distance, bool normalize,
                   const double* p, const double* n, int m, double* gp, double* gn);

// c(u) = max over t in the TWS of u.t / |u| (the cap's support value; <= 0 where the whole
// cap lies at or beyond 90 degrees from u): exactly 1 inside the cap, cos(angle(u, w_t) -
// gamma) outside it; 0 for u = 0. `grad` [6] (may be null) receives dc/du (0 inside the cap
// and where u is opposite w_t).
double tws_reach(const TaskWrenchSpace& tws, const double* u, double* grad = nullptr);

// The task-oriented epsilon (Eq. 3), eps_t = min over t in the TWS of rho(t), rho(t) the
// GWS boundary distance along t, estimated from boundary samples w [6][K] of directions u.
// Since rho(t) = min over u.t > 0 of h(u) / (u.t), h the support function, the two minima
// swap: eps_t = min over u of h(u) / c(u) with c = tws_reach, the best t for each u in
// closed form; over the samples, min over c(u_k) > 0 of h_k / c(u_k), h_k = max(0, u_k.w_k).
// No cap directions are sampled: this is the limit of bounding rho along ever more sampled
// t (what this function did before 2026-12-22, with 200 of them), and no larger than any
// such bound. 0 when some TWS direction leaves the GWS; with gamma = pi, min_k h_k (an upper
// bound of Eq. 3's epsilon, support_epsilon's starting value).
double epsilon_t(const float* w, const Directions& u, const TaskWrenchSpace& tws);

// Eq. 3's eps_t through the support function itself, as support_epsilon does for eps:
// the walk of descend_on_sphere on h(x)/c(x), h the exact support function of the
// contacts (Σ_i max(0, g_i), the model's face_support) and c = tws_reach, from the
// `starts` samples of smallest h_k/c(u_k) (epsilon_t's value is the best of them). Always
// an upper bound of eps_t (a value of h/c), 0 when a TWS direction has no support; with
// gamma = pi it is support_epsilon. `direction` is the u where it was found; the TWS
// direction of the minimum is tws_support(tws, direction), along which the ray leaves W at
// `value`. p' [m][3] in the samples' frame, n [m][3], w [6][K].
SupportEpsilon support_epsilon_t(const ContactModel& model, const Friction& friction, const double* p,
                                 const double* n, int m, const Directions& u, const float* w,
                                 const TaskWrenchSpace& tws, int starts = 16);

// epsilon_t for many boundary estimates over the same directions u (a job's metric): c(u_k)
// prepared once (K doubles), then one pass over the samples a case. Thread-safe (const).
class TaskEpsilon {
 public:
  TaskEpsilon(const Directions& u, const TaskWrenchSpace& tws);
  double operator()(const float* w) const;  // w [6][K]

 private:
  const Directions& u_;
  std::vector<double> reach_;  // [K] c(u_k)
};

// Directions uniform in the TWS cap (for epsilon_t and tests), [count][6] row-major.
std::vector<double> sample_cap(const TaskWrenchSpace& tws, std::int64_t count, std::uint64_t seed);

}  // namespace dexwrench
