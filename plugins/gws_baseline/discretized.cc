#include "discretized.h"

#include <libqhull_r/qhull_ra.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "dexwrench/error.h"
#include "dexwrench/gws.h"

namespace dexwrench {
namespace {

// Qhull's options: "Qx" (exact pre-merges), what scipy.spatial.ConvexHull passes in
// 5-d and more and Qhull's own default there. Not scipy's "Qt": triangulating the
// merged facets adds nothing we read (the vertices and the facet hyperplanes stay the
// same) and costs about 60% more time; being generous to the baseline keeps the
// comparison honest. Not "QJ": joggling would move the points off the Minkowski sum,
// and they must stay exact members of the true GWS.
// When Qx fails on nearly degenerate input (a "wide merge" topology error), Q12 lets
// Qhull accept the wide merge. Truly degenerate input still fails (and is reported).
constexpr const char* kQhullOptions[] = {"qhull Qx", "qhull Qx Q12"};

struct Hull {
  std::vector<int> vertices;  // indices into the input points
  double epsilon = 0;         // min distance origin -> facet hyperplane, 0 if not inside
};

// The first line of Qhull's message that names an error (QHnnnn), for our Error.
std::string qhull_message(const std::string& log) {
  std::size_t at = log.find("QH");
  if (at == std::string::npos) at = 0;
  std::size_t end = log.find('\n', at);
  std::string line = log.substr(at, end == std::string::npos ? std::string::npos : end - at);
  if (line.size() > 300) line = line.substr(0, 300) + "...";
  return line;
}

// Convex hull of N points in R^6 [N][6] with one set of Qhull options; false (and
// Qhull's message in `error`) if Qhull fails. Qhull's messages never reach stdout.
bool try_convex_hull_6d(std::vector<double>& points, const char* qhull_options, Hull& hull,
                        std::string& error) {
  const int count = static_cast<int>(points.size() / 6);
  char* log_data = nullptr;
  std::size_t log_size = 0;
  FILE* log = open_memstream(&log_data, &log_size);
  if (!log) throw Error("gws.discretized: could not open a buffer for Qhull's messages");

  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, log);
  std::string option_text = qhull_options;
  std::vector<char> options(option_text.begin(), option_text.end());
  options.push_back('\0');
  const int code = qh_new_qhull(qh, 6, count, points.data(), False, options.data(), nullptr, log);

  // Read the hull before freeing Qhull's memory.
  hull = Hull{};
  if (code == 0) {
    vertexT* vertex;
    FORALLvertices hull.vertices.push_back(qh_pointid(qh, vertex->point));
    // Facet hyperplanes: normal . x + offset = 0, outward unit normal, so the origin
    // is inside iff every offset < 0, at distance -offset from each.
    double nearest = std::numeric_limits<double>::infinity();
    bool inside = true;
    facetT* facet;
    FORALLfacets {
      if (!(facet->offset < 0)) inside = false;
      nearest = std::min(nearest, -facet->offset);
    }
    hull.epsilon = inside ? nearest : 0.0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(log);
  const std::string text = log_data ? std::string(log_data, log_size) : std::string();
  std::free(log_data);

  if (code != 0) error = qhull_message(text);
  return code == 0;
}

Hull convex_hull_6d(std::vector<double>& points) {
  Hull hull;
  std::string error;
  for (const char* options : kQhullOptions)
    if (try_convex_hull_6d(points, options, hull, error)) return hull;
  throw Error("gws.discretized: Qhull could not build the hull of " + std::to_string(points.size() / 6) +
              " wrenches (degenerate input, e.g. contacts whose wrenches span fewer than "
              "6 dimensions): " + error);
}

}  // namespace

std::int64_t discretized_point_count(int edges, int m) {
  std::int64_t count = 1;
  for (int i = 0; i < m; ++i) {
    if (count > std::numeric_limits<std::int64_t>::max() / (edges + 1))
      return std::numeric_limits<std::int64_t>::max();
    count *= edges + 1;
  }
  return count;
}

void tangent_basis(const double* n, double* d, double* e) {
  // d = a x n / |a x n| with a the coordinate axis least aligned with n; e = n x d.
  int axis = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(n[c]) < std::abs(n[axis])) axis = c;
  double a[3] = {0, 0, 0};
  a[axis] = 1;
  d[0] = a[1] * n[2] - a[2] * n[1];
  d[1] = a[2] * n[0] - a[0] * n[2];
  d[2] = a[0] * n[1] - a[1] * n[0];
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int c = 0; c < 3; ++c) d[c] /= len;
  e[0] = n[1] * d[2] - n[2] * d[1];
  e[1] = n[2] * d[0] - n[0] * d[2];
  e[2] = n[0] * d[1] - n[1] * d[0];
}

std::vector<double> discretized_points(const double* p, const double* n, int m, double mu,
                                       int edges) {
  // Vertex wrenches per contact: [m][d+1][6], vertex 0 the origin.
  const int v = edges + 1;
  std::vector<double> vertex(static_cast<std::size_t>(m) * v * 6, 0.0);
  for (int i = 0; i < m; ++i) {
    const double* pi = p + 3 * i;
    const double* ni = n + 3 * i;
    double d[3], e[3];
    tangent_basis(ni, d, e);
    for (int j = 0; j < edges; ++j) {
      const double angle = 2.0 * M_PI * j / edges;
      const double c = mu * std::cos(angle), s = mu * std::sin(angle);
      const double f[3] = {ni[0] + c * d[0] + s * e[0], ni[1] + c * d[1] + s * e[1],
                           ni[2] + c * d[2] + s * e[2]};
      double* w = vertex.data() + (static_cast<std::size_t>(i) * v + j + 1) * 6;
      w[0] = f[0];
      w[1] = f[1];
      w[2] = f[2];
      w[3] = pi[1] * f[2] - pi[2] * f[1];
      w[4] = pi[2] * f[0] - pi[0] * f[2];
      w[5] = pi[0] * f[1] - pi[1] * f[0];
    }
  }

  // Every combination of one vertex per contact, as a mixed-radix counter.
  const std::int64_t count = discretized_point_count(edges, m);
  std::vector<double> out(static_cast<std::size_t>(count) * 6);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < count; ++k) {
    double w[6] = {0, 0, 0, 0, 0, 0};
    std::int64_t rest = k;
    for (int i = 0; i < m; ++i) {
      const double* vi = vertex.data() + (static_cast<std::size_t>(i) * v + rest % v) * 6;
      rest /= v;
      for (int j = 0; j < 6; ++j) w[j] += vi[j];
    }
    for (int j = 0; j < 6; ++j) out[6 * k + j] = w[j];
  }
  return out;
}

DiscretizedGws::DiscretizedGws(DiscretizedOptions options) : options_(options) {
  require(options_.edges >= 3 && options_.edges <= 32,
          "gws.discretized: edges: expected an integer in [3, 32], got " +
              std::to_string(options_.edges));
  require(options_.max_points >= 1 && options_.max_points <= std::numeric_limits<int>::max(),
          "gws.discretized: max_points: expected an integer in [1, 2147483647], got " +
              std::to_string(options_.max_points));
}

std::string DiscretizedGws::label() const {
  return "baseline d=" + std::to_string(options_.edges);
}

BoundaryEstimate DiscretizedGws::estimate(const double* p, const double* n, int m,
                                          const Friction& friction) const {
  // Input checks: contacts, friction, and the size guard before any allocation.
  check_contacts(p, n, m);
  require(std::isfinite(friction.mu) && friction.mu > 0,
          "gws.discretized: mu: expected a friction coefficient > 0, got " +
              std::to_string(friction.mu));
  require(friction.torsional == 0,
          "gws.discretized: models point contacts with friction only; torsional friction "
          "must be 0, got " + std::to_string(friction.torsional));
  const std::int64_t count = discretized_point_count(options_.edges, m);
  require(count <= options_.max_points,
          "gws.discretized: (edges + 1)^m = " + std::to_string(options_.edges + 1) + "^" +
              std::to_string(m) + " = " + std::to_string(count) +
              " points would be needed, more than max_points = " +
              std::to_string(options_.max_points) + "; lower edges or raise max_points");

  const auto start = std::chrono::steady_clock::now();
  BoundaryEstimate out;
  out.frame = normalization_of(p, m, options_.normalize);
  std::vector<double> normalized(3 * static_cast<std::size_t>(m));
  apply_normalization(out.frame, p, m, normalized.data());
  // Unit normals exactly (check_contacts allows 1e-3).
  std::vector<double> unit(n, n + 3 * m);
  for (int i = 0; i < m; ++i) {
    double* ni = unit.data() + 3 * i;
    const double len = std::sqrt(ni[0] * ni[0] + ni[1] * ni[1] + ni[2] * ni[2]);
    for (int c = 0; c < 3; ++c) ni[c] /= len;
  }

  // Minkowski sum, then its hull; the hull vertices are the boundary points.
  std::vector<double> sum =
      discretized_points(normalized.data(), unit.data(), m, friction.mu, options_.edges);
  const Hull hull = convex_hull_6d(sum);
  out.points.reserve(hull.vertices.size() * 6);
  for (int id : hull.vertices)
    out.points.insert(out.points.end(), sum.begin() + 6 * id, sum.begin() + 6 * id + 6);
  out.epsilon = hull.epsilon;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace dexwrench
