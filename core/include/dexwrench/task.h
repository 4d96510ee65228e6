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

// The task-oriented epsilon (Eq. 3) estimated from boundary samples w [6][K] of
// directions u: for each of `cap_samples` directions t uniform in the TWS cap, the
// boundary distance along t is bounded by min over u_k.t > 0 of (u_k.w_k)/(u_k.t)
// (the support function over the ray); epsilon_t is the smallest such bound. It is 0
// when some TWS direction lies outside the GWS. With gamma = pi it estimates epsilon.
double epsilon_t(const float* w, const Directions& u, const TaskWrenchSpace& tws,
                 std::int64_t cap_samples, std::uint64_t seed);

// epsilon_t for many boundary estimates over the same directions u (a job's metric): the
// cap directions t_c and, for each, the u_k with u_k.t_c > 0 in decreasing u_k.t_c are
// prepared once; a case then leaves a direction t_c as soon as no remaining u_k can lower
// the bound, since h_k / (u_k.t_c) >= min_j h_j / (u_k.t_c). The value is epsilon_t's.
// Thread-safe (const); holds about 6 bytes x cap_samples x K.
class TaskEpsilon {
 public:
  TaskEpsilon(const Directions& u, const TaskWrenchSpace& tws, std::int64_t cap_samples, std::uint64_t seed);
  double operator()(const float* w) const;  // w [6][K]

 private:
  const Directions& u_;
  std::vector<std::int64_t> first_;  // [C + 1]: t_c's entries are [first_[c], first_[c + 1])
  std::vector<std::int32_t> index_;  // k, by decreasing u_k.t_c
  std::vector<double> dot_;          // u_k.t_c
};

// Directions uniform in the TWS cap (for epsilon_t and tests), [count][6] row-major.
std::vector<double> sample_cap(const TaskWrenchSpace& tws, std::int64_t count, std::uint64_t seed);

}  // namespace dexwrench
