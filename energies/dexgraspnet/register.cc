// The only file of energy_dexgraspnet that talks to the registry.
#include <memory>
#include <nlohmann/json.hpp>

#include "dexgraspnet_energies.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_energy_dexgraspnet(Registry& registry) {
  registry.add<Energy>(
      {"energy.dgn_contact",
       "DexGraspNet's E_fc + w_dis E_dis: force-closure residual |sum [n; n x x]|^2 and summed |distance| of k "
       "contacts picked among candidate points on the links, each index redrawn with a probability at every "
       "proposal of an optimizer that proposes (optimizer.annealing)",
       {int_key("contacts", 4, 1, 64, "contacts per pose (DexGraspNet's n_contact)"),
        number_key("switch_probability", 0.5, 0, 1, "probability of redrawing each contact index per proposal"),
        number_key("distance_weight", 100, 0, 1e9,
                   "w_dis: weight of E_dis (sum of |signed distance| of the contacts, m) beside E_fc; the two share "
                   "the contact sample, so they are one energy"),
        bool_key("normal_gradient", true,
                 "differentiate E_fc through the contact normals too; false: normals held fixed, as DexGraspNet "
                 "(torchsdf marks them non-differentiable)"),
        json_key("candidates", "[{\"link\": NAME, \"side\": [x, y, z], \"count\": N}, ...]: candidate points per "
                               "link, on its collision spheres facing `side` (link frame); omit: the fingers' "
                               "contact points"),
        int_key("seed", 0, 0, 1'000'000'000, "seed of the initial contact indices and of the redraws")},
       [](const Config& c) {
         return std::make_unique<dgn::ContactEnergy>(static_cast<int>(c.integer("contacts")), c.number("switch_probability"),
                                                     c.number("distance_weight"), c.boolean("normal_gradient"), c.json("candidates"),
                                                     static_cast<std::uint64_t>(c.integer("seed")), c.where());
       }});
  registry.add<Energy>(
      {"energy.dgn_penetration",
       "DexGraspNet's E_pen: sum over object surface samples of their depth inside the hand (the deepest "
       "collision sphere), metres",
       {int_key("points", 2000, 1, 100000, "object surface samples (farthest-point sampled; DexGraspNet's num_samples)"),
        int_key("seed", 0, 0, 1'000'000'000, "seed of the surface samples")},
       [](const Config& c) {
         return std::make_unique<dgn::SurfacePenetrationEnergy>(static_cast<int>(c.integer("points")),
                                                                static_cast<std::uint64_t>(c.integer("seed")));
       }});
  registry.add<Energy>(
      {"energy.dgn_self_penetration",
       "DexGraspNet's E_spen: sum over ordered pairs of distinct hand keypoints of max(0, threshold - distance), metres",
       {json_key("keypoints", "{LINK: [[x, y, z], ...], ...}: keypoints in link frames; omit: the collision spheres' centres"),
        number_key("threshold", 0.02, 0, 1, "distance below which two keypoints penetrate, metres")},
       [](const Config& c) {
         return std::make_unique<dgn::KeypointSelfPenetrationEnergy>(c.json("keypoints"), c.number("threshold"), c.where());
       }});
}

}  // namespace dexwrench::plugins
