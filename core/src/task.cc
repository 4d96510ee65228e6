#include "dexwrench/task.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dexwrench/error.h"
#include "dexwrench/random.h"

namespace dexwrench {
namespace {

// Support values h_k = u_k . w_k of boundary samples w [6][K] (>= 0: the GWS contains the origin).
std::vector<double> support_values(const float* w, const Directions& u) {
  const std::int64_t K = u.count;
  std::vector<double> h(K);
  for (std::int64_t k = 0; k < K; ++k) {
    double s = 0;
    for (int j = 0; j < 6; ++j) s += double(u.values[j * K + k]) * w[j * K + k];
    h[k] = std::max(0.0, s);
  }
  return h;
}

double dot6(const double* a, const double* b) {
  double s = 0;
  for (int j = 0; j < 6; ++j) s += a[j] * b[j];
  return s;
}

}  // namespace

TaskWrenchSpace make_tws(const std::vector<double>& w, double gamma_deg) {
  require(w.size() == 6, "tws.w: expected 6 numbers [force; torque], got " + std::to_string(w.size()));
  double len2 = 0;
  for (double x : w) {
    require(std::isfinite(x), "tws.w: expected finite numbers");
    len2 += x * x;
  }
  require(len2 > 0, "tws.w: expected a non-zero wrench direction");
  require(std::isfinite(gamma_deg) && gamma_deg >= 0 && gamma_deg <= 180,
          "tws.gamma_deg: expected a number in [0, 180], got " + std::to_string(gamma_deg));
  TaskWrenchSpace tws;
  for (int j = 0; j < 6; ++j) tws.w[j] = w[j] / std::sqrt(len2);
  tws.gamma = gamma_deg * M_PI / 180.0;
  return tws;
}

void tws_support(const TaskWrenchSpace& tws, const double* u, double* out) {
  const double len = std::sqrt(dot6(u, u));
  const double c = dot6(u, tws.w) / (len > 0 ? len : 1);
  // Inside the cap the best unit vector is u itself.
  if (len > 0 && c >= std::cos(tws.gamma)) {
    for (int j = 0; j < 6; ++j) out[j] = u[j] / len;
    return;
  }
  // Otherwise the cap's rim point in the plane of w_t and u.
  double perp[6], perp_len2 = 0;
  for (int j = 0; j < 6; ++j) {
    perp[j] = u[j] - dot6(u, tws.w) * tws.w[j];
    perp_len2 += perp[j] * perp[j];
  }
  if (perp_len2 < 1e-24) {
    // u opposite w_t: every rim point is a maximizer; take the one along the axis least like w_t.
    int axis = 0;
    for (int j = 1; j < 6; ++j)
      if (std::abs(tws.w[j]) < std::abs(tws.w[axis])) axis = j;
    for (int j = 0; j < 6; ++j) perp[j] = (j == axis) - tws.w[axis] * tws.w[j];
    perp_len2 = dot6(perp, perp);
  }
  const double inv = 1.0 / std::sqrt(perp_len2);
  for (int j = 0; j < 6; ++j)
    out[j] = std::cos(tws.gamma) * tws.w[j] + std::sin(tws.gamma) * perp[j] * inv;
}

std::vector<double> tws_support_all(const TaskWrenchSpace& tws, const Directions& u) {
  const std::int64_t K = u.count;
  std::vector<double> out(6 * static_cast<std::size_t>(K));
  for (std::int64_t k = 0; k < K; ++k) {
    double uk[6], s[6];
    for (int j = 0; j < 6; ++j) uk[j] = u.values[j * K + k];
    tws_support(tws, uk, s);
    for (int j = 0; j < 6; ++j) out[j * K + k] = s[j];
  }
  return out;
}

double task_energy(const ContactModel& model, const Friction& friction, const Directions& u,
                   const std::vector<double>& tws_points, TaskDistance distance, bool normalize,
                   const double* p, const double* n, int m, double* gp, double* gn) {
  const std::int64_t K = u.count;
  require(static_cast<std::int64_t>(tws_points.size()) == 6 * K,
          "task_energy: tws_points must be tws_support_all of the same directions");
  // Forward: normalized contacts, then the GWS support points in double precision.
  const Normalization frame = normalization_of(p, m, normalize);
  std::vector<double> pn(3 * m), ud(u.values.begin(), u.values.end()), w(6 * K);
  apply_normalization(frame, p, m, pn.data());
  SupportArgs<double> args;
  args.m = m;
  args.p = pn.data();
  args.n = n;
  args.u = ud.data();
  args.K = K;
  args.w = w.data();
  model.support(friction, args);

  // Energy and its adjoint with respect to every support point.
  const bool want_gradient = gp != nullptr || gn != nullptr;
  std::vector<double> gw(want_gradient ? 6 * K : 0);
  double energy = 0;
  for (std::int64_t k = 0; k < K; ++k) {
    double wk[6], tk[6];
    for (int j = 0; j < 6; ++j) {
      wk[j] = w[j * K + k];
      tk[j] = tws_points[j * K + k];
    }
    if (distance == TaskDistance::kCosine) {
      const double len = std::sqrt(dot6(wk, wk));
      if (len < 1e-12) continue;  // cos of the zero vector: 0, and no gradient
      const double c = dot6(tk, wk) / len;
      energy -= c;
      if (want_gradient)
        for (int j = 0; j < 6; ++j) gw[j * K + k] = -(tk[j] / len - c * wk[j] / (len * len));
    } else {
      for (int j = 0; j < 6; ++j) {
        energy += (wk[j] - tk[j]) * (wk[j] - tk[j]);
        if (want_gradient) gw[j * K + k] = 2 * (wk[j] - tk[j]);
      }
    }
  }
  if (!want_gradient) return energy;

  // Backward through the contact model, then through the normalization.
  std::vector<double> gpn(3 * m), gnn(3 * m);
  SupportVjpArgs<double> vjp;
  vjp.forward = args;
  vjp.gw = gw.data();
  vjp.gp = gpn.data();
  vjp.gn = gnn.data();
  model.support_vjp(friction, vjp);
  if (gp) normalization_vjp(p, m, normalize, gpn.data(), gp);
  if (gn) std::copy(gnn.begin(), gnn.end(), gn);
  return energy;
}

std::vector<double> sample_cap(const TaskWrenchSpace& tws, std::int64_t count, std::uint64_t seed) {
  // Rejection from the uniform sphere when the cap is large; otherwise sample the
  // angle from the cap's area density sin^4 and a uniform direction around w_t.
  std::vector<double> out;
  out.reserve(6 * count);
  Rng rng(seed);
  const double cos_gamma = std::cos(tws.gamma);
  const bool rejection = tws.gamma > M_PI / 3;
  while (static_cast<std::int64_t>(out.size()) < 6 * count) {
    double x[6], len2 = 0;
    for (double& xi : x) {
      xi = rng.normal();
      len2 += xi * xi;
    }
    if (len2 < 1e-20) continue;
    for (double& xi : x) xi /= std::sqrt(len2);
    if (rejection) {
      if (dot6(x, tws.w) < cos_gamma) continue;
      out.insert(out.end(), x, x + 6);
      continue;
    }
    // Angle theta in [0, gamma] with density proportional to sin^4(theta).
    double theta;
    do theta = rng.uniform() * tws.gamma;
    while (rng.uniform() > std::pow(std::sin(theta) / std::sin(std::min(tws.gamma, M_PI / 2)), 4));
    double perp[6], perp2 = 0;
    for (int j = 0; j < 6; ++j) perp[j] = x[j] - dot6(x, tws.w) * tws.w[j];
    perp2 = dot6(perp, perp);
    if (perp2 < 1e-20) continue;
    for (int j = 0; j < 6; ++j)
      out.push_back(std::cos(theta) * tws.w[j] + std::sin(theta) * perp[j] / std::sqrt(perp2));
  }
  return out;
}

double tws_reach(const TaskWrenchSpace& tws, const double* u, double* grad) {
  if (grad) std::fill(grad, grad + 6, 0.0);
  const double len = std::sqrt(dot6(u, u));
  if (!(len > 0)) return 0;
  // cos and sin of theta = angle(u, w_t); inside the cap (theta <= gamma) the best t is u.
  const double cos_theta = std::clamp(dot6(u, tws.w) / len, -1.0, 1.0);
  if (cos_theta >= std::cos(tws.gamma)) return 1.0;
  const double sin_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
  // Outside: the rim point in the plane of w_t and u, at theta - gamma from u.
  const double reach = cos_theta * std::cos(tws.gamma) + sin_theta * std::sin(tws.gamma);
  if (grad && sin_theta > 1e-12) {
    // d cos(theta - gamma) = sin(theta - gamma) (w_t - cos_theta u/|u|) / (|u| sin_theta) . du
    const double s = (sin_theta * std::cos(tws.gamma) - cos_theta * std::sin(tws.gamma)) / (len * sin_theta);
    for (int j = 0; j < 6; ++j) grad[j] = s * (tws.w[j] - cos_theta * u[j] / len);
  }
  return reach;
}

TaskEpsilon::TaskEpsilon(const Directions& u, const TaskWrenchSpace& tws) : u_(u) {
  const std::int64_t K = u.count;
  reach_.resize(static_cast<std::size_t>(K));
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < K; ++k) {
    double uk[6];
    for (int j = 0; j < 6; ++j) uk[j] = u.values[j * K + k];
    reach_[k] = tws_reach(tws, uk);
  }
}

double TaskEpsilon::operator()(const float* w) const {
  const std::vector<double> h = support_values(w, u_);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < h.size(); ++k)
    if (reach_[k] > 1e-9) best = std::min(best, h[k] / reach_[k]);
  return std::isfinite(best) ? best : 0.0;
}

double epsilon_t(const float* w, const Directions& u, const TaskWrenchSpace& tws) {
  return TaskEpsilon(u, tws)(w);
}

SupportEpsilon support_epsilon_t(const ContactModel& model, const Friction& friction, const double* p,
                                 const double* n, int m, const Directions& u, const float* w,
                                 const TaskWrenchSpace& tws, int starts) {
  const std::int64_t K = u.count;
  const std::vector<double> h = support_values(w, u);
  std::vector<double> score(h.size(), std::numeric_limits<double>::infinity());
  for (std::int64_t k = 0; k < K; ++k) {
    double uk[6];
    for (int j = 0; j < 6; ++j) uk[j] = u.values[j * K + k];
    const double c = tws_reach(tws, uk);
    if (c > 1e-9) score[k] = h[k] / c;
  }
  // h/c on the sphere, with its subgradient by the quotient rule.
  const auto ratio = [&](const double* x, double* grad) {
    double dc[6];
    const double c = tws_reach(tws, x, dc);
    if (!(c > 1e-9)) {
      std::fill(grad, grad + 6, 0.0);
      return std::numeric_limits<double>::infinity();
    }
    const double value = support_function(model, friction, p, n, m, x, grad);
    for (int j = 0; j < 6; ++j) grad[j] = (grad[j] * c - value * dc[j]) / (c * c);  // d(h/c)
    return value / c;
  };
  return descend_on_sphere(ratio, u, score, starts);
}

}  // namespace dexwrench
