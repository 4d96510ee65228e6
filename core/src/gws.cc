#include "dexwrench/gws.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "dexwrench/error.h"
#include "dexwrench/random.h"

namespace dexwrench {

Directions sample_directions(std::int64_t count, std::uint64_t seed) {
  require(count > 0, "samples: expected a number of directions >= 1, got " + std::to_string(count));
  Directions u;
  u.count = count;
  u.values.resize(6 * static_cast<std::size_t>(count));
  // Fixed-size chunks with their own streams: the result does not depend on the thread count.
  constexpr std::int64_t kChunk = 4096;
  const std::int64_t chunks = (count + kChunk - 1) / kChunk;
#pragma omp parallel for schedule(static) if (chunks > 4)
  for (std::int64_t c = 0; c < chunks; ++c) {
    Rng rng(mix_seed(seed, static_cast<std::uint64_t>(c)));
    const std::int64_t end = std::min(count, (c + 1) * kChunk);
    for (std::int64_t k = c * kChunk; k < end; ++k) {
      double x[6], norm2 = 0;
      do {
        norm2 = 0;
        for (double& xi : x) {
          xi = rng.normal();
          norm2 += xi * xi;
        }
      } while (norm2 < 1e-20);
      const double inv = 1.0 / std::sqrt(norm2);
      for (int j = 0; j < 6; ++j) u.values[j * count + k] = static_cast<float>(x[j] * inv);
    }
  }
  return u;
}

Normalization normalization_of(const double* p, int m, bool normalize) {
  require(m > 0, "contacts: expected at least one contact");
  Normalization frame;
  if (!normalize) return frame;
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < 3; ++c) frame.center[c] += p[3 * i + c] / m;
  double spread = 0;
  for (int i = 0; i < m; ++i) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) d2 += (p[3 * i + c] - frame.center[c]) * (p[3 * i + c] - frame.center[c]);
    spread += std::sqrt(d2) / m;
  }
  // One contact (or coincident ones): nothing to scale by; centring alone.
  frame.scale = spread > 1e-12 ? spread : 1.0;
  return frame;
}

void apply_normalization(const Normalization& frame, const double* p, int m, double* out) {
  for (int i = 0; i < m; ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = (p[3 * i + c] - frame.center[c]) / frame.scale;
}

void normalization_vjp(const double* p, int m, bool normalize, const double* g, double* g_out) {
  if (!normalize) {
    std::copy(g, g + 3 * m, g_out);
    return;
  }
  // p'_i = r_i / d with r_i = p_i - mean, d = mean_i |r_i|.
  const Normalization frame = normalization_of(p, m, true);
  const double d = frame.scale;
  double mean_g[3] = {0, 0, 0}, mean_rhat[3] = {0, 0, 0}, g_dot_r = 0;
  std::vector<double> rhat(3 * m);
  for (int i = 0; i < m; ++i) {
    double r[3], len = 0;
    for (int c = 0; c < 3; ++c) {
      r[c] = p[3 * i + c] - frame.center[c];
      len += r[c] * r[c];
      mean_g[c] += g[3 * i + c] / m;
      g_dot_r += g[3 * i + c] * r[c];
    }
    len = std::sqrt(len);
    for (int c = 0; c < 3; ++c) {
      rhat[3 * i + c] = len > 0 ? r[c] / len : 0;
      mean_rhat[c] += rhat[3 * i + c] / m;
    }
  }
  // dE/dp_j = (g_j - mean g)/d - (sum_i g_i.r_i)/d^2 * (rhat_j - mean rhat)/m
  for (int j = 0; j < m; ++j)
    for (int c = 0; c < 3; ++c)
      g_out[3 * j + c] = (g[3 * j + c] - mean_g[c]) / d -
                         g_dot_r / (d * d) * (rhat[3 * j + c] - mean_rhat[c]) / m;
}

void check_contacts(const double* p, const double* n, int m) {
  require(m > 0, "contacts: expected at least one contact");
  for (int i = 0; i < m; ++i) {
    const std::string at = "contact " + std::to_string(i);
    double len2 = 0;
    for (int c = 0; c < 3; ++c) {
      require(std::isfinite(p[3 * i + c]), at + ": point is not finite");
      require(std::isfinite(n[3 * i + c]), at + ": normal is not finite");
      len2 += n[3 * i + c] * n[3 * i + c];
    }
    require(std::abs(std::sqrt(len2) - 1.0) < 1e-3,
            at + ": expected a unit normal, got length " + std::to_string(std::sqrt(len2)));
  }
}

double min_norm(const float* w, std::int64_t K) {
  double best = std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(min : best) if (K > 50000)
  for (std::int64_t k = 0; k < K; ++k) {
    double n2 = 0;
    for (int j = 0; j < 6; ++j) n2 += double(w[j * K + k]) * w[j * K + k];
    best = std::min(best, n2);
  }
  return std::sqrt(best);
}

namespace {

void normalize6(double* v) {
  double len = 0;
  for (int j = 0; j < 6; ++j) len += v[j] * v[j];
  len = std::sqrt(len);
  for (int j = 0; j < 6; ++j) v[j] /= len;
}

// v minus its component along the unit u, normalized; false if nothing is left.
bool tangent(const double* u, double* v) {
  double along = 0, len = 0;
  for (int j = 0; j < 6; ++j) along += u[j] * v[j];
  for (int j = 0; j < 6; ++j) v[j] -= along * u[j], len += v[j] * v[j];
  if (len < 1e-24) return false;
  normalize6(v);
  return true;
}

}  // namespace

double support_function(const ContactModel& model, const Friction& f, const double* p, const double* n, int m,
                        const double* u, double* grad) {
  double h = 0, g[6];
  if (grad) std::fill(grad, grad + 6, 0.0);
  for (int i = 0; i < m; ++i) {
    const double value = model.face_support(f, p + 3 * i, n + 3 * i, u, grad ? g : nullptr);
    if (value <= 0) continue;
    h += value;
    if (grad)
      for (int j = 0; j < 6; ++j) grad[j] += g[j];
  }
  return h;
}

SupportEpsilon descend_on_sphere(const SphereObjective& f, const Directions& u, const std::vector<double>& score,
                                 int starts) {
  constexpr int kCandidates = 64;
  const std::int64_t K = u.count;
  SupportEpsilon best;
  best.value = std::numeric_limits<double>::infinity();
  if (K <= 0) return {};
  require(static_cast<std::int64_t>(score.size()) == K, "descend_on_sphere: expected a score per direction");
  std::vector<std::pair<double, std::int64_t>> ranked(static_cast<std::size_t>(K));
  for (std::int64_t k = 0; k < K; ++k) ranked[k] = {score[k], k};
  const auto count = static_cast<std::size_t>(std::clamp<std::int64_t>(starts, 1, K));
  std::partial_sort(ranked.begin(), ranked.begin() + count, ranked.end());
  Rng rng(0x5eedULL);  // the same walk on every machine
  for (std::size_t s = 0; s < count && std::isfinite(ranked[s].first); ++s) {
    double x[6], grad[6] = {}, trial[6], tgrad[6];
    for (int j = 0; j < 6; ++j) x[j] = u.values[j * K + ranked[s].second];
    normalize6(x);
    double h = f(x, grad);
    int evaluations = 0;  // a bound for safety; a walk takes a few thousand
    for (double step = 0.1; step > 1e-9 && h > 0 && evaluations < 200000;) {
      // Candidates: the negative subgradient along the sphere and kCandidates random tangent
      // directions; the best of them is taken (narrow valleys and kinks stall fewer).
      double best_value = h, best_x[6] = {}, best_grad[6] = {};
      for (int c = 0; c <= kCandidates; ++c) {
        double d[6];
        if (c == 0) {
          for (int j = 0; j < 6; ++j) d[j] = -grad[j];
        } else {
          for (int j = 0; j < 6; ++j) d[j] = rng.normal();
        }
        if (!tangent(x, d)) continue;
        for (int j = 0; j < 6; ++j) trial[j] = x[j] + step * d[j];
        normalize6(trial);
        const double value = f(trial, tgrad);
        ++evaluations;
        if (value < best_value) {
          best_value = value;
          std::copy(trial, trial + 6, best_x);
          std::copy(tgrad, tgrad + 6, best_grad);
        }
      }
      if (best_value < h) {
        h = best_value;
        std::copy(best_x, best_x + 6, x);
        std::copy(best_grad, best_grad + 6, grad);
      } else {
        step *= 0.85;
      }
    }
    if (h < best.value) {
      best.value = std::max(h, 0.0);
      std::copy(x, x + 6, best.direction);
    }
    if (best.value <= 0) break;  // a direction with no support: not force closure
  }
  if (!std::isfinite(best.value)) return {};
  return best;
}

SupportEpsilon support_epsilon(const ContactModel& model, const Friction& friction, const double* p,
                               const double* n, int m, const Directions& u, const float* w, int starts) {
  // Starts: the sampled directions of smallest u_k . w_k (that is h(u_k) for the exact mapping).
  const std::int64_t K = u.count;
  std::vector<double> score(static_cast<std::size_t>(std::max<std::int64_t>(K, 0)));
  for (std::int64_t k = 0; k < K; ++k) {
    double dot = 0;
    for (int j = 0; j < 6; ++j) dot += double(u.values[j * K + k]) * w[j * K + k];
    score[k] = dot;
  }
  return descend_on_sphere(
      [&](const double* x, double* grad) { return support_function(model, friction, p, n, m, x, grad); }, u, score,
      starts);
}

GwsSamples estimate_gws(const ContactModel& model, const Friction& friction, const Directions& u,
                        const double* p, const double* n, int m, bool normalize) {
  check_contacts(p, n, m);
  model.check(friction);
  GwsSamples samples;
  samples.frame = normalization_of(p, m, normalize);
  std::vector<double> normalized(3 * m);
  apply_normalization(samples.frame, p, m, normalized.data());
  std::vector<float> pf(normalized.begin(), normalized.end()), nf(n, n + 3 * m);
  samples.points.resize(6 * static_cast<std::size_t>(u.count));
  SupportArgs<float> args;
  args.m = m;
  args.p = pf.data();
  args.n = nf.data();
  args.u = u.values.data();
  args.K = u.count;
  args.w = samples.points.data();
  model.support(friction, args);
  samples.epsilon = min_norm(samples.points.data(), u.count);
  return samples;
}

}  // namespace dexwrench
