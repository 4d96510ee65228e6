// gws.discretized: the classic grasp wrench space baseline of Table I (Ferrari and
// Canny), under the L-infinity bound of the paper.
//
// Each contact's finite friction cone (height 1) becomes a pyramid with d edges:
// vertices {0, G_i (1, mu cos(2 pi j/d), mu sin(2 pi j/d))}, j = 0..d-1. The GWS is
// approximated by the Minkowski sum of the m vertex sets ((d+1)^m points in R^6) and
// its convex hull (Qhull). The boundary points are the hull vertices; epsilon is the
// distance from the origin to the nearest facet hyperplane (0 if the origin is not
// strictly inside). Exponential in m, which is the point of the comparison.
//
//   DiscretizedGws baseline({.edges = 4});
//   BoundaryEstimate b = baseline.estimate(p, n, m, {0.5});  // b.points [N][6]
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/gws_method.h"

namespace dexwrench {

struct DiscretizedOptions {
  int edges = 4;                      // d, edges of each friction pyramid
  bool normalize = true;              // contact position normalization, as ours
  std::int64_t max_points = 2000000;  // refuse when (d+1)^m exceeds this
};

class DiscretizedGws final : public GwsMethod {
 public:
  // Throws Error unless 3 <= edges <= 32 and max_points >= 1.
  explicit DiscretizedGws(DiscretizedOptions options);

  std::string label() const override;  // "baseline d=4"
  BoundaryEstimate estimate(const double* p, const double* n, int m,
                            const Friction& friction) const override;

  const DiscretizedOptions& options() const { return options_; }

 private:
  DiscretizedOptions options_;
};

// (edges + 1)^m, saturated at INT64_MAX.
std::int64_t discretized_point_count(int edges, int m);

// The Minkowski sum of the pyramids' vertex sets, [(d+1)^m][6] row-major, for
// contacts p, n [m][3] already in the frame wanted. Contact 0 varies fastest.
std::vector<double> discretized_points(const double* p, const double* n, int m, double mu,
                                       int edges);

// A unit tangent basis (d, e) of the plane normal to the unit vector n with
// n = d x e, the same for the same n on every machine.
void tangent_basis(const double* n, double* d, double* e);

}  // namespace dexwrench
