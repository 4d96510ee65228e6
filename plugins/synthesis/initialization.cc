#include "initialization.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "dexwrench/config.h"
#include "dexwrench/error.h"
#include "dexwrench/math.h"
#include "dexwrench/random.h"

namespace dexwrench {
namespace {

using V = Vec3<double>;

V unit(V v) { return (1.0 / norm(v)) * v; }

// Rotates v about the unit axis by angle (Rodrigues).
V rotate(V v, V axis, double angle) {
  return std::cos(angle) * v + std::sin(angle) * cross(axis, v) + (1 - std::cos(angle)) * dot(axis, v) * axis;
}

// Any unit vector perpendicular to a.
V perpendicular(V a) {
  const V e = std::abs(a.x) < 0.9 ? V{1, 0, 0} : V{0, 1, 0};
  return unit(e - dot(e, a) * a);
}

V random_unit(Rng& rng) {
  V v{rng.normal(), rng.normal(), rng.normal()};
  return norm(v) > 1e-12 ? unit(v) : V{0, 0, 1};
}

}  // namespace

InitSpec parse_init(const nlohmann::json& block, const std::string& where) {
  const std::vector<ConfigKey> keys = {
      numbers_key("palm_towards", {}, 3, "direction the palm faces (omit: random per pose)"),
      numbers_key("palm_position", {}, 3, "palm origin in the object frame (omit: in front of the object)"),
      numbers_key("distance", {0.02, 0.06}, 2, "palm distance range from the object, metres"),
      number_key("roll_deg", 180, 0, 180, "rotation about the palm normal, uniform in [-roll, roll]"),
      number_key("tilt_deg", 15, 0, 90, "tilt of the palm normal"),
      number_key("shift", 0.02, 0, 0.5, "translation jitter across the palm normal, metres"),
      string_key("joints", "seed", {"seed", "zero"}, "initial joint configuration")};
  const Config c = Config::parse(block.is_null() ? nlohmann::json::object() : block, keys, where, {});
  InitSpec spec;
  if (block.is_object() && block.contains("palm_towards")) {
    const auto& a = c.numbers("palm_towards");
    const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    require(len > 1e-9, child_path(where, "palm_towards") + ": expected a non-zero direction");
    spec.random_direction = false;
    for (int i = 0; i < 3; ++i) spec.towards[i] = a[i] / len;
  }
  if (block.is_object() && block.contains("palm_position")) {
    spec.has_position = true;
    for (int i = 0; i < 3; ++i) spec.position[i] = c.numbers("palm_position")[i];
  }
  const auto& d = c.numbers("distance");
  require(d[0] >= 0 && d[1] >= d[0], child_path(where, "distance") + ": expected [min, max] with 0 <= min <= max");
  spec.distance[0] = d[0];
  spec.distance[1] = d[1];
  spec.roll_deg = c.number("roll_deg");
  spec.tilt_deg = c.number("tilt_deg");
  spec.shift = c.number("shift");
  spec.seed_joints = c.string("joints") == "seed";
  return spec;
}

std::vector<double> initial_poses(const Kinematics& kinematics, const TriangleMesh& mesh,
                                  const InitSpec& spec, std::int64_t batch, std::uint64_t seed) {
  const HandModel& hand = kinematics.model();
  const int D = kinematics.q_size(), n = kinematics.dof_count();
  std::vector<double> joints = hand.seed;
  if (!spec.seed_joints)
    for (int j = 0; j < n; ++j) joints[j] = std::clamp(0.0, hand.dofs[j].lower, hand.dofs[j].upper);
  // The object's centre (vertex mean) for placing the palm in front of it.
  V centre{0, 0, 0};
  const std::int64_t V_count = mesh.vertex_count();
  for (std::int64_t v = 0; v < V_count; ++v) centre = centre + (1.0 / V_count) * load3(&mesh.vertices[3 * v]);

  std::vector<double> q(D * batch);
  for (std::int64_t b = 0; b < batch; ++b) {
    Rng rng(mix_seed(seed, static_cast<std::uint64_t>(b)));
    // The palm normal: given or random, then tilted.
    V a = spec.random_direction ? random_unit(rng) : load3(spec.towards);
    const double tilt = rng.uniform() * spec.tilt_deg * M_PI / 180;
    a = unit(rotate(a, rotate(perpendicular(a), a, rng.uniform() * 2 * M_PI), tilt));
    // Where: in front of the object's extent along -a, or around the given position.
    V position;
    if (spec.has_position) {
      position = load3(spec.position);
    } else {
      double extent = 0;
      for (std::int64_t v = 0; v < V_count; ++v) extent = std::max(extent, dot(load3(&mesh.vertices[3 * v]) - centre, -1.0 * a));
      const double distance = spec.distance[0] + rng.uniform() * (spec.distance[1] - spec.distance[0]);
      position = centre - (extent + distance) * a;
    }
    const V across1 = perpendicular(a), across2 = cross(a, across1);
    position = position + (spec.shift * (2 * rng.uniform() - 1)) * across1 + (spec.shift * (2 * rng.uniform() - 1)) * across2;
    // The palm frame's columns: normal, thumb direction, finger direction.
    const V thumb = rotate(perpendicular(a), a, (2 * rng.uniform() - 1) * spec.roll_deg * M_PI / 180);
    const V finger = cross(a, thumb);
    const double rotation[9] = {a.x, thumb.x, finger.x, a.y, thumb.y, finger.y, a.z, thumb.z, finger.z};
    const double palm[3] = {position.x, position.y, position.z};
    kinematics.root_pose_for_palm(rotation, palm, joints.data(), &q[D * b]);
    std::copy(joints.begin(), joints.end(), &q[D * b + 7]);
  }
  return q;
}

}  // namespace dexwrench
