// A way of estimating the grasp wrench space boundary of one case, so that the
// sanity-check experiment (Tables I-II) compares methods named in a pipeline:
// the sampled support mapping of this project and the classic discretization
// baseline are both plugins of kind "gws".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/contact_model.h"
#include "dexwrench/gws.h"

namespace dexwrench {

struct BoundaryEstimate {
  std::vector<double> points;  // [N][6] row-major: points on (or near) the boundary
  Normalization frame;         // the frame the points are expressed in
  double epsilon = 0;          // the method's own epsilon metric
  double seconds = 0;          // wall time of the estimate itself
};

class GwsMethod {
 public:
  static constexpr const char* kKind = "gws";
  virtual ~GwsMethod() = default;
  // Short label for tables ("ours K=1e6", "baseline d=4").
  virtual std::string label() const = 0;
  // One case: m contacts p, n [m][3] (object frame, inward unit normals).
  virtual BoundaryEstimate estimate(const double* p, const double* n, int m,
                                    const Friction& friction) const = 0;
};

}  // namespace dexwrench
