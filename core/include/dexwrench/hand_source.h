// Hands for experiments: a plugin of kind "hand" yields one HandModel
// (`hand.urdf` reads a URDF and its sidecar JSON; see hands/README.md).
#pragma once

#include "dexwrench/hand.h"

namespace dexwrench {

class HandSource {
 public:
  static constexpr const char* kKind = "hand";
  virtual ~HandSource() = default;
  // The hand, checked (check_hand passes).
  virtual HandModel load() const = 0;
};

}  // namespace dexwrench
