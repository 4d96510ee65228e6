// `hand.urdf`: a hand from a URDF and its sidecar JSON (hands/README.md describes the sidecar).
#pragma once

#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/hand_source.h"

namespace dexwrench::hands {

class UrdfHand final : public HandSource {
 public:
  // path (required): the sidecar JSON.
  static std::vector<ConfigKey> keys();
  // Loads and checks both files now, so a bad hand fails at construction.
  explicit UrdfHand(const Config& config);
  HandModel load() const override { return model_; }

 private:
  HandModel model_;
};

// What UrdfHand does, without a Config: reads the sidecar at `path` and the URDF it names
// (relative to the sidecar), keeps the tree below `root_link` and checks the result. Errors
// name the file and the JSON path or URDF element:
//   "hands/allegro/allegro.json: fingers.index.link: no link 'link_3.0_tipp' in allegro.urdf".
HandModel load_hand(const std::string& path);

}  // namespace dexwrench::hands
