// dexwrench gws: boundary samples of the grasp wrench space of given contacts.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "dexwrench/contacts_file.h"
#include "dexwrench/cuda.h"
#include "dexwrench/error.h"
#include "dexwrench/gws.h"
#include "dexwrench/io.h"
#include "dexwrench/pipeline.h"
#include "dexwrench/registry.h"
#include "dexwrench/task.h"

namespace dexwrench::cli {
namespace {

void append_rows(std::string& out, const float* soa, std::int64_t K) {
  char buffer[32];
  out += "[";
  for (std::int64_t k = 0; k < K; ++k) {
    out += k ? ",[" : "[";
    for (int j = 0; j < 6; ++j) {
      std::snprintf(buffer, sizeof buffer, j ? ",%.9g" : "%.9g", soa[j * K + k]);
      out += buffer;
    }
    out += "]";
  }
  out += "]";
}

std::vector<float> rows_of(const float* soa, std::int64_t K) {
  std::vector<float> rows(6 * K);
  for (std::int64_t k = 0; k < K; ++k)
    for (int j = 0; j < 6; ++j) rows[6 * k + j] = soa[j * K + k];
  return rows;
}

}  // namespace

int run_gws(const Registry& registry, const GwsOptions& o) {
  // Contacts, checked point by point.
  const ContactsFile contacts = read_contacts(o.contacts);
  const std::vector<double>& p = contacts.points;
  const std::vector<double>& n = contacts.normals;
  const int m = contacts.count();
  if (o.samples < 1) throw Error("--samples: expected K >= 1, got " + std::to_string(o.samples));
  // Per direction: the direction and the boundary point (floats), their row copies, the
  // text of both in the JSON (grown by doubling) and the .npy bytes: about 0.5 kB.
  require_memory(520.0 * static_cast<double>(o.samples), "--samples " + std::to_string(o.samples),
                 "use fewer samples");

  // The contact model plugin and its friction.
  nlohmann::json block = {{"type", "contact." + o.model}, {"delta_deg", o.delta_deg}};
  const auto model = registry.create<ContactModel>(block, "--model " + o.model);
  const Friction friction{o.mu, o.mu2};
  try {
    model->check(friction);
  } catch (...) {
    rethrow_with_context("--mu/--mu2");
  }

  // The task wrench space, when asked for epsilon_t.
  TaskWrenchSpace tws;
  if (!o.tws.empty()) {
    try {
      tws = make_tws(o.tws, o.gamma_deg);
    } catch (...) {
      rethrow_with_context("--tws/--gamma");
    }
  }

  const Directions u = sample_directions(o.samples, o.seed);
  const bool normalize = !o.no_normalize;
  const auto start = std::chrono::steady_clock::now();
  GwsSamples samples;
  if (o.backend == "cuda") {
    if (!cuda_available()) throw Error("--backend cuda: " + cuda_device_description());
    check_contacts(p.data(), n.data(), m);
    samples.frame = normalization_of(p.data(), m, normalize);
    std::vector<double> pn(3 * m);
    apply_normalization(samples.frame, p.data(), m, pn.data());
    std::vector<float> pf(pn.begin(), pn.end()), nf(n.begin(), n.end());
    samples.points.resize(6 * u.count);
    CudaGws cuda(u);
    cuda.estimate(*model, friction, pf.data(), nf.data(), m, samples.points.data());
    samples.epsilon = min_norm(samples.points.data(), u.count);
  } else {
    samples = estimate_gws(*model, friction, u, p.data(), n.data(), m, normalize);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Eq. 3's epsilon through the exact support function, refined from the samples (gws.h).
  std::vector<double> normalized(3 * m);
  apply_normalization(samples.frame, p.data(), m, normalized.data());
  const double epsilon_support =
      support_epsilon(*model, friction, normalized.data(), n.data(), m, u, samples.points.data()).value;

  // Eq. 3's epsilon_t likewise: from the samples (the cap in closed form) and refined.
  double epsilon_t_sampled = 0, epsilon_t_support = 0;
  if (!o.tws.empty()) {
    epsilon_t_sampled = epsilon_t(samples.points.data(), u, tws);
    epsilon_t_support =
        support_epsilon_t(*model, friction, normalized.data(), n.data(), m, u, samples.points.data(), tws).value;
  }

  // Output: written whole to a temporary file, then renamed.
  std::string out = "{\"epsilon\":";
  char buffer[200];
  std::snprintf(buffer, sizeof buffer,
                "%.12g,\"epsilon_support\":%.12g,\"center\":[%.12g,%.12g,%.12g],\"scale\":%.12g,",
                samples.epsilon, epsilon_support, samples.frame.center[0], samples.frame.center[1],
                samples.frame.center[2], samples.frame.scale);
  out += buffer;
  std::snprintf(buffer, sizeof buffer,
                "\"normalized\":%s,\"model\":\"contact.%s\",\"mu\":%.12g,\"mu2\":%.12g,"
                "\"delta_deg\":%.12g,\"samples\":%lld,\"seed\":%llu,\"backend\":\"%s\",",
                normalize ? "true" : "false", o.model.c_str(), o.mu, o.mu2, o.delta_deg,
                static_cast<long long>(o.samples), static_cast<unsigned long long>(o.seed),
                o.backend.c_str());
  out += buffer;
  if (!o.tws.empty()) {
    std::snprintf(buffer, sizeof buffer,
                  "\"tws\":[%.12g,%.12g,%.12g,%.12g,%.12g,%.12g],\"gamma_deg\":%.12g,\"epsilon_t\":%.12g,"
                  "\"epsilon_t_support\":%.12g,",
                  tws.w[0], tws.w[1], tws.w[2], tws.w[3], tws.w[4], tws.w[5], o.gamma_deg, epsilon_t_sampled,
                  epsilon_t_support);
    out += buffer;
  }
  out += "\"directions\":";
  append_rows(out, u.values.data(), u.count);
  out += ",\"points\":";
  append_rows(out, samples.points.data(), u.count);
  out += "}\n";
  // All of the output or none of it (a full disk must not leave the .npy files alone).
  std::vector<std::pair<std::string, std::string>> files;
  if (o.npy) {
    files.emplace_back(o.out + ".directions.npy", npy_bytes(rows_of(u.values.data(), u.count), {u.count, 6}));
    files.emplace_back(o.out + ".points.npy", npy_bytes(rows_of(samples.points.data(), u.count), {u.count, 6}));
  }
  files.emplace_back(o.out, std::move(out));
  write_files_atomic(files);
  std::printf("%d contacts, K = %lld, epsilon = %.6g (the smallest sampled |w|; by the support function %.6g),"
              " %.1f ms (%s) -> %s\n",
              m, static_cast<long long>(o.samples), samples.epsilon, epsilon_support, seconds * 1e3,
              o.backend.c_str(), o.out.c_str());
  if (!o.tws.empty())
    std::printf("epsilon_t = %.6g from the samples, %.6g by the support function (gamma %g deg)\n", epsilon_t_sampled,
                epsilon_t_support, o.gamma_deg);
  return 0;
}

}  // namespace dexwrench::cli
