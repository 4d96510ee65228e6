// The grasp wrench space boundary estimator (paper Sec. IV-A).
//
//   s_W(u_k) = sum_i G_i s_F(G_i^T u_k),  k = 1..K,  u_k uniform on S^5,
//
// after contact position normalization p'_i = (p_i - mean) / d with
// d = mean |p_i - mean| (on by default). Linear in m and K.
//
//   auto model = registry.create<ContactModel>(block, "pipeline.json: contact");
//   Directions u = sample_directions(100000, /*seed=*/0);
//   GwsSamples s = estimate_gws(*model, {0.5}, u, points, normals, m, /*normalize=*/true);
//   // s.points: [6][K] boundary points in the normalized frame; s.epsilon = min |w_k|
//   // (the paper's estimate); support_epsilon(...) refines Eq. 3's epsilon from them
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dexwrench/contact_model.h"

namespace dexwrench {

// K unit vectors in R^6, structure of arrays: values[j * count + k] is component j of u_k.
struct Directions {
  std::int64_t count = 0;
  std::vector<float> values;  // [6][K]
};

// K directions uniform on S^5 (normalized Gaussian vectors) from `seed`; the same
// seed gives the same directions on every machine.
Directions sample_directions(std::int64_t count, std::uint64_t seed);

// The frame of contact position normalization: p' = (p - center) / scale.
struct Normalization {
  double center[3] = {0, 0, 0};
  double scale = 1.0;
};

// Normalization of m contact positions [m][3]; identity when `normalize` is false.
// With a single contact (or coincident ones) the scale is 1. Throws Error if m == 0.
Normalization normalization_of(const double* p, int m, bool normalize);
// p' for all m points, [m][3] -> [m][3].
void apply_normalization(const Normalization& frame, const double* p, int m, double* out);
// Chain rule through the normalization: dE/dp from dE/dp' (both [m][3]).
void normalization_vjp(const double* p, int m, bool normalize, const double* g_normalized,
                       double* g_out);

// Throws Error naming the contact unless every point is finite and every normal is a
// finite unit vector (|n| within 1e-3 of 1).
void check_contacts(const double* p, const double* n, int m);

struct GwsSamples {
  std::vector<float> points;  // [6][K], normalized frame when normalizing
  Normalization frame;
  double epsilon = 0;         // min_k |w_k|
};

// CPU estimate of one case of m contacts (p, n [m][3], object frame).
GwsSamples estimate_gws(const ContactModel& model, const Friction& friction,
                        const Directions& u, const double* p, const double* n, int m,
                        bool normalize);

// Smallest |w_k| over samples [6][K].
double min_norm(const float* w, std::int64_t K);

// The exact support function of W: h(u) = max_{w in W} u.w = sum_i max(0, g_i(u)), g_i the
// model's face_support of contact i; `grad` [6] (may be null) receives a subgradient (dh/du
// where it exists). p, n [m][3] in the frame the caller works in; u [6].
double support_function(const ContactModel& model, const Friction& friction, const double* p, const double* n,
                        int m, const double* u, double* grad);

// Eq. 3's epsilon, the distance from the origin to the GWS boundary, through the support
// function h(u) = max_{w in W} u.w = sum_i max(0, g_i(u)) (the model's exact face_support):
// h(u) >= epsilon for every unit u, with equality where the ball of radius epsilon touches
// the boundary. Starts from the `starts` sampled directions of smallest u_k.w_k and walks each
// downhill on the sphere (at each step the best of the subgradient and 32 random tangent
// directions; the step shrinks by 0.7 where none is lower, down to 1e-9 rad). The result is always an upper bound of epsilon (a value of h) and
// tight at the minimum it finds; 0 when some h(u) <= 0 (not force closure). min_norm, the
// paper's estimate (the smallest sampled |w_k|), lies above it: boundary samples seldom land
// on the flat parts of the boundary, where the nearest point usually is (docs/gws.md).
// p' [m][3] in the frame of the samples (normalized when they are), n [m][3], w [6][K].
// `direction` is where it was found: there the boundary point value * direction has the
// supporting plane of normal direction (the ray along it leaves W at distance value).
struct SupportEpsilon {
  double value = 0;
  double direction[6] = {0, 0, 0, 0, 0, 0};
};
SupportEpsilon support_epsilon(const ContactModel& model, const Friction& friction, const double* p,
                               const double* n, int m, const Directions& u, const float* w, int starts = 16);

// support_epsilon's walk for any f(x, grad) on the unit sphere of R^6 (value, and a
// subgradient into grad [6] or zeros: the random candidates descend without one; +inf
// where f is undefined): from the `starts` directions u_k of smallest score[k] (score [K];
// +inf: never a start), each walked downhill; the lowest value (clamped at 0) and where.
using SphereObjective = std::function<double(const double* x, double* grad)>;
SupportEpsilon descend_on_sphere(const SphereObjective& f, const Directions& u, const std::vector<double>& score,
                                 int starts);

}  // namespace dexwrench
