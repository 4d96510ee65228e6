// Per-kind step sizes of optimizers that step each tangent group by its own size
// (optimizer.greedy_gd, optimizer.bodex). Header-only.
#pragma once

#include <vector>

#include "dexwrench/optimizer.h"

namespace dexwrench {

struct StepsByKind {
  double translation = 0, rotation = 0, joints = 0, other = 0;
};

// The step of each tangent coordinate [T], from its group's kind.
inline std::vector<double> steps_by_kind(const std::vector<TangentGroup>& groups, const StepsByKind& steps) {
  std::vector<double> out;
  for (const TangentGroup& group : groups) {
    double step = steps.other;
    switch (group.kind) {
      case TangentKind::kTranslation: step = steps.translation; break;
      case TangentKind::kRotation: step = steps.rotation; break;
      case TangentKind::kJoints: step = steps.joints; break;
      case TangentKind::kOther: step = steps.other; break;
    }
    out.insert(out.end(), group.size, step);
  }
  return out;
}

}  // namespace dexwrench
