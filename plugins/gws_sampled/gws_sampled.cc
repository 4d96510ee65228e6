#include "gws_sampled.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "dexwrench/error.h"

namespace dexwrench {

SampledGws::SampledGws(std::unique_ptr<ContactModel> model, std::int64_t samples,
                       std::uint64_t seed, bool normalize, bool cuda)
    : model_(std::move(model)),
      directions_(sample_directions(samples, seed)),
      normalize_(normalize),
      cuda_(cuda) {
  if (cuda_) device_ = std::make_unique<CudaGws>(directions_);
}

std::string SampledGws::label() const {
  char text[96];
  std::snprintf(text, sizeof text, "ours K=%.0e delta=%g%s%s", double(directions_.count),
                model_->delta() * 180.0 / M_PI, normalize_ ? "" : " no-CPN", cuda_ ? " (cuda)" : "");
  return text;
}

BoundaryEstimate SampledGws::estimate(const double* p, const double* n, int m,
                                      const Friction& friction) const {
  const std::int64_t K = directions_.count;
  const auto start = std::chrono::steady_clock::now();
  GwsSamples samples;
  if (cuda_) {
    check_contacts(p, n, m);
    samples.frame = normalization_of(p, m, normalize_);
    std::vector<double> pn(3 * m);
    apply_normalization(samples.frame, p, m, pn.data());
    std::vector<float> pf(pn.begin(), pn.end()), nf(n, n + 3 * m);
    samples.points.resize(6 * K);
    device_->estimate(*model_, friction, pf.data(), nf.data(), m, samples.points.data());
    samples.epsilon = min_norm(samples.points.data(), K);
  } else {
    samples = estimate_gws(*model_, friction, directions_, p, n, m, normalize_);
  }
  BoundaryEstimate out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.frame = samples.frame;
  out.epsilon = samples.epsilon;
  // Row-major [K][6] for the caller (outside the timing).
  out.points.resize(6 * K);
  for (std::int64_t k = 0; k < K; ++k)
    for (int j = 0; j < 6; ++j) out.points[6 * k + j] = samples.points[j * K + k];
  return out;
}

}  // namespace dexwrench
