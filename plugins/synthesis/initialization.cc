#include "initialization.h"

#include <algorithm>
#include <array>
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

// Row-major 3x3 products and elementary rotations.
using M3 = std::array<double, 9>;
M3 mul(const M3& a, const M3& b) {
  M3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}
V apply(const M3& r, V v) {
  return {r[0] * v.x + r[1] * v.y + r[2] * v.z, r[3] * v.x + r[4] * v.y + r[5] * v.z,
          r[6] * v.x + r[7] * v.y + r[8] * v.z};
}
M3 rot_z(double a) { return {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1}; }
M3 rot_x(double a) { return {1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)}; }
// transforms3d's euler2mat(a, b, c, 'rzxz').
M3 euler_zxz(double a, double b, double c) { return mul(mul(rot_z(a), rot_x(b)), rot_z(c)); }

// The object's convex hull through its vertices: the support function of the hull inflated
// radially (each vertex v moved by `inflate` along v - centre), the point where a ray from
// the centre leaves that inflated hull, and the closest point of the hull itself.
class Hull {
 public:
  Hull(const TriangleMesh& mesh, double inflate) {
    const std::int64_t count = mesh.vertex_count();
    for (std::int64_t v = 0; v < count; ++v) centre_ = centre_ + (1.0 / count) * load3(&mesh.vertices[3 * v]);
    for (std::int64_t v = 0; v < count; ++v) {
      const V r = load3(&mesh.vertices[3 * v]) - centre_;
      points_.push_back(r);
      inflated_.push_back(norm(r) > 1e-12 ? r + (inflate / norm(r)) * r : r);
    }
    // Support values of the inflated hull on a Fibonacci sphere of directions.
    constexpr int kDirections = 2000;
    for (int k = 0; k < kDirections; ++k) {
      const double z = 1 - (2.0 * k + 1) / kDirections, r = std::sqrt(1 - z * z), phi = k * M_PI * (3 - std::sqrt(5.0));
      const V w{r * std::cos(phi), r * std::sin(phi), z};
      double h = -1e300;
      for (const V& p : inflated_) h = std::max(h, dot(w, p));
      directions_.push_back(w);
      support_.push_back(h);
    }
  }
  // Where the ray centre + t u (t > 0) leaves the inflated hull: t = min_w h(w) / (w . u)
  // over the directions facing u (an upper bound that is tight to the directions' spacing).
  V exit_point(V u) const {
    double t = 1e300;
    for (std::size_t k = 0; k < directions_.size(); ++k) {
      const double c = dot(directions_[k], u);
      if (c > 0.2) t = std::min(t, support_[k] / c);
    }
    return centre_ + t * u;
  }
  // The closest point of the (uninflated) hull to x: Frank-Wolfe with exact line search.
  V closest(V x) const {
    const V y = x - centre_;
    V c = points_.front();
    for (const V& p : points_)
      if (norm(p - y) < norm(c - y)) c = p;
    for (int it = 0; it < 500; ++it) {
      const V g = c - y;
      V s = points_.front();
      for (const V& p : points_)
        if (dot(g, p) < dot(g, s)) s = p;
      const V d = s - c;
      const double dd = dot(d, d);
      if (dd < 1e-18 || dot(g, d) >= -1e-15) break;
      c = c + std::clamp(-dot(g, d) / dd, 0.0, 1.0) * d;
    }
    return centre_ + c;
  }

 private:
  V centre_{0, 0, 0};
  std::vector<V> points_, inflated_, directions_;
  std::vector<double> support_;
};

// A normal sample about mu with sigma, truncated to [lower, upper] by rejection (as
// torch.nn.init.trunc_normal_ draws).
double truncated_normal(Rng& rng, double mu, double sigma, double lower, double upper) {
  if (sigma <= 0 || upper <= lower) return std::clamp(mu, lower, upper);
  for (int tries = 0; tries < 1000; ++tries) {
    const double x = mu + sigma * rng.normal();
    if (x >= lower && x <= upper) return x;
  }
  return std::clamp(mu, lower, upper);
}

// DexGraspNet's initialization (InitSpec::convex_hull).
std::vector<double> convex_hull_poses(const Kinematics& kinematics, const TriangleMesh& mesh,
                                      const InitSpec& spec, std::int64_t batch, std::uint64_t seed) {
  const HandModel& hand = kinematics.model();
  const int D = kinematics.q_size(), n = kinematics.dof_count();
  require(hand.palm.link == 0, "task.init.method: convex_hull places the root link and needs the palm frame on it; "
                               "hand '" + hand.name + "' has it on link '" + hand.links[hand.palm.link].name + "'");
  require(spec.joints_mu.empty() || static_cast<int>(spec.joints_mu.size()) == n,
          "task.init.joints_mu: expected " + std::to_string(n) + " values (one per dof of " + hand.name + "), got " +
              std::to_string(spec.joints_mu.size()));
  const Hull hull(mesh, spec.inflate);
  // The palm frame in the root frame: columns normal, thumb, finger.
  const auto& pr = hand.palm.pose.rotation;
  const V normal{pr[0], pr[3], pr[6]}, thumb{pr[1], pr[4], pr[7]}, finger{pr[2], pr[5], pr[8]};
  const double a = spec.approach_deg * M_PI / 180;
  // The hand's rotation that takes its approach direction to +z and the thumb direction to
  // +x (DexGraspNet's rotation_hand, a rotation of -60 deg about the Shadow's x axis).
  const V approach = unit(std::cos(a) * finger + std::sin(a) * normal), side = cross(approach, thumb);
  const M3 to_z{thumb.x, thumb.y, thumb.z, side.x, side.y, side.z, approach.x, approach.y, approach.z};
  const M3 palm_rotation{pr[0], pr[1], pr[2], pr[3], pr[4], pr[5], pr[6], pr[7], pr[8]};
  const V palm_origin = load3(hand.palm.pose.translation.data());

  std::vector<double> q(D * batch);
  for (std::int64_t b = 0; b < batch; ++b) {
    Rng rng(mix_seed(seed, static_cast<std::uint64_t>(b)));
    // p on the inflated hull, n from p towards the closest point of the hull.
    const V p = hull.exit_point(random_unit(rng));
    const V nv = unit(hull.closest(p) - p);
    const double distance = spec.distance[0] + rng.uniform() * (spec.distance[1] - spec.distance[0]);
    const double deviate = (2 * rng.uniform() - 1) * spec.jitter_deg * M_PI / 180;
    const double process = 2 * M_PI * rng.uniform(), spin = 2 * M_PI * rng.uniform();
    const M3 global = euler_zxz(std::atan2(nv.y, nv.x) - M_PI / 2, -std::acos(std::clamp(nv.z, -1.0, 1.0)), 0);
    const M3 local = euler_zxz(process, deviate, spin);
    const M3 tilted = mul(global, local);
    const M3 root = mul(tilted, to_z);
    const V translation = p - distance * apply(tilted, V{0, 0, 1});
    // The root pose through the palm frame it implies.
    const M3 palm = mul(root, palm_rotation);
    const V palm_position = translation + apply(root, palm_origin);
    std::vector<double> joints(n);
    for (int j = 0; j < n; ++j) {
      const HandDof& dof = hand.dofs[j];
      const double mu = spec.joints_mu.empty() ? hand.seed[j] : spec.joints_mu[j];
      joints[j] = truncated_normal(rng, mu, spec.joint_jitter * (dof.upper - dof.lower), dof.lower, dof.upper);
    }
    const double position[3] = {palm_position.x, palm_position.y, palm_position.z};
    kinematics.root_pose_for_palm(palm.data(), position, joints.data(), &q[D * b]);
    std::copy(joints.begin(), joints.end(), &q[D * b + 7]);
  }
  return q;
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
      string_key("joints", "seed", {"seed", "zero"}, "initial joint configuration"),
      string_key("method", "palm", {"palm", "convex_hull"},
                 "palm: the palm faces the object from `distance`; convex_hull: DexGraspNet's, the "
                 "root `distance` behind a point of the inflated convex hull"),
      number_key("inflate", 0.2, 0, 1, "convex_hull: how far the hull is inflated, metres"),
      number_key("jitter_deg", 30, 0, 90, "convex_hull: tilt of the approach direction, uniform in [-jitter, jitter]"),
      number_key("approach_deg", 60, 0, 90,
                 "convex_hull: angle of the approach direction from the finger direction towards the palm normal"),
      numbers_key("joints_mu", {}, -1, "convex_hull: mean joint values, one per dof (omit: the seed)"),
      number_key("joint_jitter", 0.1, 0, 1, "convex_hull: joint sigma as a fraction of the joint range")};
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
  spec.convex_hull = c.string("method") == "convex_hull";
  spec.inflate = c.number("inflate");
  spec.jitter_deg = c.number("jitter_deg");
  spec.approach_deg = c.number("approach_deg");
  if (block.is_object() && block.contains("joints_mu")) spec.joints_mu = c.numbers("joints_mu");
  spec.joint_jitter = c.number("joint_jitter");
  return spec;
}

std::vector<double> initial_poses(const Kinematics& kinematics, const TriangleMesh& mesh,
                                  const InitSpec& spec, std::int64_t batch, std::uint64_t seed) {
  if (spec.convex_hull) return convex_hull_poses(kinematics, mesh, spec, batch, seed);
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
