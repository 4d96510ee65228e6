#include "gws_table_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "dexwrench/error.h"
#include "dexwrench/io.h"
#include "dexwrench/object_source.h"
#include "dexwrench/progress.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "exact_metrics.h"

namespace dexwrench {
namespace {

double paper_value(const nlohmann::json& paper, const char* key) {
  const auto found = paper.find(key);
  return found != paper.end() && found->is_number() ? found->get<double>() : NAN;
}

double mean_of(const std::vector<double>& xs) {
  double s = 0;
  for (double x : xs) s += x;
  return xs.empty() ? NAN : s / xs.size();
}

std::string cell(double x, const char* format) {
  if (!std::isfinite(x)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, format, x);
  return text;
}

// Times in the paper's style: 20, 4e3, 2e5.
std::string time_cell(double ms) {
  if (!std::isfinite(ms)) return "-";
  if (ms < 100) return cell(ms, ms < 1 ? "%.3f" : "%.1f");
  const int exponent = static_cast<int>(std::floor(std::log10(ms)));
  const double mantissa = ms / std::pow(10.0, exponent);
  char text[32];
  std::snprintf(text, sizeof text, "%.1fe%d", mantissa, exponent);
  return text;
}

}  // namespace

GwsTableJob::GwsTableJob(const Registry& registry, const Config& config)
    : title_(config.string("title")),
      output_(config.string("output")),
      mus_(config.numbers("mu")),
      cases_(config.integer("cases")),
      rle_points_(config.integer("rle_points")),
      sp_probes_(config.integer("sp_probes")),
      max_attempts_(config.integer("max_attempts")),
      seed_(static_cast<std::uint64_t>(config.integer("seed"))),
      force_closure_(config.boolean("force_closure")) {
  for (double mu : mus_) require(mu > 0, config.where("mu") + ": expected friction coefficients > 0");

  // Objects and the exact model that the metrics measure against.
  nlohmann::json objects = config.json("objects");
  if (objects.is_null()) objects = {{"type", "object.procedural"}};
  objects_ = registry.create<ObjectSource>(objects, config.where("objects"))->meshes();
  require(!objects_.empty(), config.where("objects") + ": expected at least one object");
  nlohmann::json truth = config.json("truth");
  if (truth.is_null()) truth = {{"type", "contact.pcf"}, {"delta_deg", 0}};
  truth_ = registry.create<ContactModel>(truth, config.where("truth"));
  require(truth_->delta() == 0, config.where("truth") + ": the reference model must be exact (delta_deg 0)");

  // Columns: every method is built (and so validated) before anything runs.
  const nlohmann::json& columns = config.json("columns");
  const std::string at = config.where("columns");
  require(columns.is_array() && !columns.empty(), at + ": expected a non-empty array of columns");
  const std::vector<ConfigKey> column_keys = {
      required(string_key("label", "", {}, "column heading")),
      int_key("m", 5, 1, 64, "number of contacts"),
      int_key("cases", -1, -1, 1000000, "cases for this column (-1: all of the job's)"),
      required(json_key("method", "the gws method block")),
      json_key("paper", "the paper's figures: {\"rle\": 0.43, \"sp\": 0.29, \"t_ms\": 20}")};
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string where = index_path(at, i);
    const Config c = Config::parse(columns[i], column_keys, where, {});
    require(!c.json("method").is_null(), child_path(where, "method") + ": missing required key");
    Column column;
    column.label = c.string("label");
    column.m = static_cast<int>(c.integer("m"));
    column.cases = c.integer("cases") < 0 ? cases_ : std::min(cases_, c.integer("cases"));
    column.method = registry.create<GwsMethod>(c.json("method"), child_path(where, "method"));
    const nlohmann::json& paper = c.json("paper");
    column.paper_rle = paper_value(paper, "rle");
    column.paper_sp = paper_value(paper, "sp");
    column.paper_t_ms = paper_value(paper, "t_ms");
    columns_.push_back(std::move(column));
  }
}

// Case c uses object c mod O and friction c mod F: with O = 49 and F = 4 (coprime) the
// first 196 cases are every (object, mu) pair once, and a short prefix already mixes both.
std::vector<GwsTableJob::Case> GwsTableJob::make_cases(int m) const {
  std::vector<Case> cases;
  for (std::int64_t c = 0; c < cases_; ++c) {
    Case item;
    const TriangleMesh& mesh = objects_[c % objects_.size()];
    item.object = mesh.name;
    item.mu = mus_[c % mus_.size()];
    for (item.attempts = 1; item.attempts <= max_attempts_; ++item.attempts) {
      const std::uint64_t s = mix_seed(seed_, static_cast<std::uint64_t>(m) * 1000003 + c * 1009 + item.attempts);
      SurfaceSamples samples = sample_surface(mesh, m, s);
      item.p = std::move(samples.points);
      item.n = std::move(samples.normals);
      if (!force_closure_) break;
      const Normalization frame = normalization_of(item.p.data(), m, true);
      std::vector<double> pn(3 * m);
      apply_normalization(frame, item.p.data(), m, pn.data());
      if (is_force_closure(*truth_, {item.mu}, pn.data(), item.n.data(), m)) break;
    }
    if (item.attempts <= max_attempts_) cases.push_back(std::move(item));
  }
  return cases;
}

int GwsTableJob::run(const JobContext& context) {
  struct Result {
    std::vector<double> rle, sp, t_ms, epsilon, points;
    std::vector<std::string> failures;  // cases the method could not estimate, with why
  };
  std::vector<Result> results(columns_.size());
  std::map<int, std::vector<Case>> cases_by_m;
  std::int64_t total = 0;
  for (const Column& column : columns_) total += column.cases;
  Progress progress("gws_table: cases", total, context.quiet);

  for (std::size_t ci = 0; ci < columns_.size(); ++ci) {
    const Column& column = columns_[ci];
    if (!cases_by_m.count(column.m)) cases_by_m[column.m] = make_cases(column.m);
    const std::vector<Case>& cases = cases_by_m[column.m];
    Result& r = results[ci];
    for (std::int64_t c = 0; c < std::min<std::int64_t>(column.cases, cases.size()); ++c) {
      const Case& item = cases[c];
      const Friction friction{item.mu};
      // A method that fails on one case (Qhull on a degenerate hull) is reported, not fatal.
      BoundaryEstimate est;
      try {
        est = column.method->estimate(item.p.data(), item.n.data(), column.m, friction);
      } catch (const Error& e) {
        r.failures.push_back("case " + std::to_string(c) + " (" + item.object + "): " + e.what());
        progress.advance();
        continue;
      }
      const std::int64_t N = static_cast<std::int64_t>(est.points.size() / 6);
      // The contacts in the frame of the method's points, for the exact ray lengths.
      std::vector<double> pn(3 * column.m);
      apply_normalization(est.frame, item.p.data(), column.m, pn.data());
      Rng rng(mix_seed(seed_, 7919 * ci + c));
      std::vector<double> errors;
      for (std::int64_t tries = 0; tries < 4 * rle_points_ && static_cast<std::int64_t>(errors.size()) < rle_points_; ++tries) {
        const double* w = &est.points[6 * std::min<std::int64_t>(N - 1, static_cast<std::int64_t>(rng.uniform() * N))];
        double len2 = 0;
        for (int j = 0; j < 6; ++j) len2 += w[j] * w[j];
        if (len2 < 1e-24) continue;  // the origin: no direction to measure along
        errors.push_back(relative_length_error(*truth_, friction, pn.data(), item.n.data(), column.m, w));
      }
      r.rle.push_back(mean_of(errors));
      r.sp.push_back(sparsity(est.points.data(), N, sp_probes_, mix_seed(seed_, c)));
      r.t_ms.push_back(est.seconds * 1e3);
      r.epsilon.push_back(est.epsilon);
      r.points.push_back(static_cast<double>(N));
      progress.advance();
    }
  }
  progress.finish();

  // The table, ours beside the paper's.
  std::string md = "## " + title_ + "\n\n";
  md += "| column | m | cases | RLE (1e-2) | paper | SP (rad) | paper | t (ms) | paper | epsilon | points |\n";
  md += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  nlohmann::json doc = {{"title", title_}, {"columns", nlohmann::json::array()}};
  std::string notes;  // below the table
  std::printf("\n%s\n%-26s %2s %5s | %8s %6s | %6s %6s | %9s %7s | %8s\n", title_.c_str(), "column",
              "m", "cases", "RLE1e-2", "paper", "SP", "paper", "t(ms)", "paper", "epsilon");
  for (std::size_t ci = 0; ci < columns_.size(); ++ci) {
    const Column& c = columns_[ci];
    const Result& r = results[ci];
    const double rle = mean_of(r.rle) * 100, sp = mean_of(r.sp), t = mean_of(r.t_ms);
    const std::string row[] = {c.label, std::to_string(c.m), std::to_string(r.rle.size()),
                               cell(rle, "%.2f"), cell(c.paper_rle, "%.2f"), cell(sp, "%.3f"),
                               cell(c.paper_sp, "%.2f"), time_cell(t), time_cell(c.paper_t_ms),
                               cell(mean_of(r.epsilon), "%.3f"), cell(mean_of(r.points), "%.0f")};
    md += "|";
    for (const auto& x : row) md += " " + x + " |";
    md += "\n";
    std::printf("%-26s %2d %5zu | %8s %6s | %6s %6s | %9s %7s | %8s\n", c.label.c_str(), c.m,
                r.rle.size(), row[3].c_str(), row[4].c_str(), row[5].c_str(), row[6].c_str(),
                row[7].c_str(), row[8].c_str(), row[9].c_str());
    doc["columns"].push_back({{"label", c.label}, {"m", c.m}, {"cases", r.rle.size()},
                              {"rle_1e-2", rle}, {"sp_rad", sp}, {"t_ms", t},
                              {"epsilon", mean_of(r.epsilon)}, {"points", mean_of(r.points)},
                              {"paper", {{"rle_1e-2", std::isfinite(c.paper_rle) ? nlohmann::json(c.paper_rle) : nlohmann::json()},
                                         {"sp_rad", std::isfinite(c.paper_sp) ? nlohmann::json(c.paper_sp) : nlohmann::json()},
                                         {"t_ms", std::isfinite(c.paper_t_ms) ? nlohmann::json(c.paper_t_ms) : nlohmann::json()}}},
                              {"failures", r.failures},
                              {"per_case", {{"rle", r.rle}, {"sp", r.sp}, {"t_ms", r.t_ms}, {"epsilon", r.epsilon}}}});
    for (const std::string& failure : r.failures)
      notes += "\n" + c.label + " (m = " + std::to_string(c.m) + ") failed on " + failure + "\n";
  }
  std::int64_t skipped = 0;
  for (const auto& [m, cases] : cases_by_m) {
    skipped += cases_ - static_cast<std::int64_t>(cases.size());
    double attempts = 0;
    for (const Case& c : cases) attempts += c.attempts;
    doc["sampling"][std::to_string(m)] = {{"cases", cases.size()}, {"mean_attempts", cases.empty() ? 0 : attempts / cases.size()}};
  }
  md += "\nRLE over " + std::to_string(rle_points_) + " random points per case against exact ray lengths; SP over " +
        std::to_string(sp_probes_) + " probe directions; t is the wall time of one estimate on this machine.\n";
  md += notes;
  if (skipped > 0) md += "\n" + std::to_string(skipped) + " case(s) found no force-closure contacts in " + std::to_string(max_attempts_) + " attempts and were left out.\n";
  make_dirs(output_);
  write_file_atomic(output_ + "/table.md", md);
  write_file_atomic(output_ + "/table.json", doc.dump(1) + "\n");
  std::printf("\nwritten: %s/table.md, %s/table.json\n", output_.c_str(), output_.c_str());
  return 0;
}

}  // namespace dexwrench
