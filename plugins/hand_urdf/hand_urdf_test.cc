#include "hand_urdf.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <omp.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "dexwrench/error.h"
#include "dexwrench/kinematics.h"
#include "dexwrench/random.h"
#include "dexwrench/registry.h"
#include "test_util.h"

namespace dexwrench::plugins {
void register_hand_urdf(Registry& registry);
}

namespace dexwrench::hands {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

std::string hand_path(const std::string& hand) {
  return std::string(DEXWRENCH_SOURCE_DIR) + "/hands/" + hand + "/" + hand + ".json";
}

// Every hand shipped in hands/ (a folder NAME holding NAME.json): a hand added there is
// checked by the kinematics tests below without editing them.
const std::vector<std::string>& shipped_hands() {
  static const std::vector<std::string> hands = [] {
    std::vector<std::string> found;
    for (const auto& entry :
         std::filesystem::directory_iterator(std::string(DEXWRENCH_SOURCE_DIR) + "/hands")) {
      const std::string name = entry.path().filename().string();
      if (entry.is_directory() && std::filesystem::exists(hand_path(name))) found.push_back(name);
    }
    std::sort(found.begin(), found.end());
    return found;
  }();
  return hands;
}

// Loaded once: the three hands are read by many tests.
const HandModel& hand_model(const std::string& hand) {
  static std::map<std::string, HandModel> cache;
  auto found = cache.find(hand);
  if (found == cache.end()) found = cache.emplace(hand, load_hand(hand_path(hand))).first;
  return found->second;
}

std::vector<double> random_q(const HandModel& hand, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> q(hand.q_size());
  for (int i = 0; i < 3; ++i) q[i] = 0.2 * (rng.uniform() - 0.5);
  for (int i = 3; i < 7; ++i) q[i] = rng.normal();
  for (int j = 0; j < hand.dof_count(); ++j) {
    const double lo = hand.dofs[j].lower, hi = hand.dofs[j].upper;
    q[7 + j] = lo + 0.01 + (hi - lo - 0.02) * rng.uniform();
  }
  return q;
}

std::vector<double> random_vector(std::size_t size, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> v(size);
  for (double& x : v) x = rng.normal();
  return v;
}

// ---- the independent reference: the URDF as urdfdom reads it, composed with Eigen ----------

// The value every URDF joint sees at q, read from the sidecar's own text rather than from the
// model: a coupling rule if there is one, else its q entry, else its <mimic>, else 0 (fixed).
double joint_value(const Json& sidecar, const urdf::ModelInterface& urdf,
                   const std::vector<double>& q, const std::string& joint) {
  const std::vector<std::string> dofs = sidecar["joints"].get<std::vector<std::string>>();
  auto entry = [&](const std::string& name) {
    const auto found = std::find(dofs.begin(), dofs.end(), name);
    return found == dofs.end() ? std::optional<double>() : q[7 + (found - dofs.begin())];
  };
  if (sidecar.contains("couplings")) {
    for (const Json& rule : sidecar["couplings"]) {
      if (rule["joint"] != joint) continue;
      double value = rule.value("offset", 0.0);
      for (const auto& term : rule["terms"].items())
        value += term.value().get<double>() * *entry(term.key());
      return value;
    }
  }
  if (const auto own = entry(joint)) return *own;
  const auto mimic = urdf.getJoint(joint)->mimic;
  if (mimic && entry(mimic->joint_name))
    return mimic->offset + mimic->multiplier * *entry(mimic->joint_name);
  return 0.0;
}

std::map<std::string, Eigen::Isometry3d> urdf_chain(const std::string& hand,
                                                    const std::vector<double>& q) {
  const std::string urdf_file =
      std::string(DEXWRENCH_SOURCE_DIR) + "/hands/" + hand + "/" + hand + ".urdf";
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file);
  const Json sidecar = Json::parse(testing::read_text(hand_path(hand)));

  std::map<std::string, Eigen::Isometry3d> poses;
  Eigen::Isometry3d root = Eigen::Isometry3d::Identity();
  root.linear() = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
  root.translation() = Eigen::Vector3d(q[0], q[1], q[2]);
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&)> visit =
      [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose) {
        poses[link->name] = pose;
        for (const auto& joint : link->child_joints) {
          const urdf::Pose& o = joint->parent_to_joint_origin_transform;
          Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
          origin.linear() =
              Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z)
                  .normalized()
                  .toRotationMatrix();
          origin.translation() = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
          const Eigen::Vector3d axis =
              Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
          const double value = joint_value(sidecar, *urdf, q, joint->name);
          Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
          if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
            motion.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
          } else if (joint->type == urdf::Joint::PRISMATIC) {
            motion.translation() = value * axis;
          }
          visit(urdf->getLink(joint->child_link_name), pose * origin * motion);
        }
      };
  visit(urdf->getLink(sidecar["root_link"].get<std::string>()), root);
  return poses;
}

// E = <w_s, spheres(q ⊕ δ)> + <w_c, contacts(q ⊕ δ)> as a function of δ, for check_gradient.
testing::GradientFunction energy_of(const Kinematics& kin, const std::vector<double>& q,
                                    const std::vector<int>& fingers, const std::vector<double>& w_s,
                                    const std::vector<double>& w_c) {
  return [&kin, q, fingers, w_s, w_c](const std::vector<double>& delta, std::vector<double>* grad) {
    std::vector<double> moved(q.size());
    kin.retract(q.data(), delta.data(), 1, moved.data());
    KinematicsState state;
    kin.forward(moved.data(), 1, fingers, state);
    double e = 0;
    for (std::size_t i = 0; i < w_s.size(); ++i) e += w_s[i] * state.spheres[i];
    for (std::size_t i = 0; i < w_c.size(); ++i) e += w_c[i] * state.contacts[i];
    if (grad) {
      grad->assign(kin.tangent_size(), 0.0);
      kin.backward(state, w_s.data(), w_c.data(), grad->data());
    }
    return e;
  };
}

std::vector<int> all_fingers(const HandModel& hand) {
  std::vector<int> fingers(hand.fingers.size());
  for (std::size_t f = 0; f < fingers.size(); ++f) fingers[f] = static_cast<int>(f);
  return fingers;
}

// ---- loading ---------------------------------------------------------------------------

TEST(HandUrdf, LoadsTheThreeHands) {
  struct Expected {
    const char* name;
    int dofs, spheres;
    const char* root;
    std::vector<std::string> fingers;
  };
  const Expected expected[] = {
      {"shadow", 22, 50, "rh_palm", {"thumb", "index", "middle", "ring", "little"}},
      {"allegro", 16, 47, "base_link", {"thumb", "index", "middle", "ring"}},
      {"leap", 16, 44, "hand_base_link", {"thumb", "index", "middle", "ring"}},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.name);
    const HandModel& hand = hand_model(e.name);
    EXPECT_EQ(hand.name, e.name);
    EXPECT_EQ(hand.dof_count(), e.dofs);
    EXPECT_EQ(hand.q_size(), 7 + e.dofs);
    EXPECT_EQ(static_cast<int>(hand.spheres.size()), e.spheres);
    EXPECT_EQ(hand.links[0].name, e.root);
    EXPECT_EQ(finger_names(hand), e.fingers);
    EXPECT_FALSE(hand.provenance.empty());
    EXPECT_NO_THROW(check_hand(hand, e.name));
  }
  // Shadow keeps the tree below the palm only: no forearm, no wrist joints.
  EXPECT_THROW(find_link(hand_model("shadow"), "rh_forearm", "x"), Error);
  EXPECT_EQ(hand_model("shadow").links.size(), 23u);
  // Allegro's fixed fingertip links are links too.
  EXPECT_EQ(hand_model("allegro").links.size(), 21u);
  EXPECT_EQ(hand_model("allegro").fingers[1].link,
            find_link(hand_model("allegro"), "link_3.0_tip", "x"));
}

TEST(HandUrdf, JointOrderIsTheBodexOrder) {
  auto names = [](const HandModel& hand) {
    std::vector<std::string> out;
    for (const HandDof& dof : hand.dofs) out.push_back(dof.name);
    return out;
  };
  EXPECT_EQ(names(hand_model("leap")),
            (std::vector<std::string>{"j1", "j0", "j2", "j3", "j5", "j4", "j6", "j7", "j9", "j8",
                                      "j10", "j11", "j12", "j13", "j14", "j15"}));
  const std::vector<std::string> shadow = names(hand_model("shadow"));
  EXPECT_EQ(shadow.front(), "rh_THJ5");
  EXPECT_EQ(shadow[5], "rh_FFJ4");
  EXPECT_EQ(shadow.back(), "rh_LFJ1");
  EXPECT_EQ(names(hand_model("allegro"))[12], "joint_12.0");
  // Links follow the q order too.
  EXPECT_EQ(hand_model("allegro").links[1].name, "link_0.0");
  EXPECT_EQ(hand_model("allegro").links[5].name, "link_3.0_tip");
}

TEST(HandUrdf, LimitsSeedAndGroupsComeThrough) {
  const HandModel& allegro = hand_model("allegro");
  EXPECT_DOUBLE_EQ(allegro.dofs[12].lower, 0.263);
  EXPECT_DOUBLE_EQ(allegro.dofs[12].upper, 1.396);
  EXPECT_DOUBLE_EQ(allegro.seed[12], 1.2);
  EXPECT_DOUBLE_EQ(allegro.seed[1], 0.6);
  ASSERT_EQ(allegro.dof_groups.size(), 1u);  // default: one group of all joints
  EXPECT_EQ(allegro.dof_groups[0].dofs.size(), 16u);
  const HandModel& shadow = hand_model("shadow");
  ASSERT_EQ(shadow.dof_groups.size(), 5u);
  EXPECT_EQ(shadow.dof_groups[0].name, "thumb");
  EXPECT_EQ(shadow.dof_groups[0].dofs.size(), 5u);
  EXPECT_EQ(shadow.dof_groups[4].dofs.size(), 5u);
  EXPECT_DOUBLE_EQ(shadow.seed[1], 1.2);
  EXPECT_DOUBLE_EQ(hand_model("leap").seed[12], 1.58);
  // Buffers on the distal links only; ignore pairs resolved to sorted link indices.
  EXPECT_DOUBLE_EQ(shadow.self_collision_buffer[find_link(shadow, "rh_ffdistal", "x")], 0.001);
  EXPECT_DOUBLE_EQ(shadow.self_collision_buffer[0], 0.0);
  EXPECT_EQ(allegro.ignore_pairs.size(), 18u);
  for (const auto& pair : allegro.ignore_pairs) EXPECT_LT(pair[0], pair[1]);
}

TEST(HandUrdf, ShadowCouplesJ1AndJ2) {
  const HandModel& shadow = hand_model("shadow");
  for (const char* finger : {"FF", "MF", "RF", "LF"}) {
    const std::string j1 = std::string("rh_") + finger + "J1",
                      j2 = std::string("rh_") + finger + "J2";
    const int d1 = find_dof(shadow, j1, "x"), d2 = find_dof(shadow, j2, "x");
    for (const std::string& name : {j1, j2}) {
      const HandJoint& joint = shadow.joints[shadow.dofs[find_dof(shadow, name, "x")].joint];
      ASSERT_EQ(joint.terms.size(), 2u) << name;
      EXPECT_EQ(joint.terms[0].dof + joint.terms[1].dof, d1 + d2);
      EXPECT_EQ(joint.terms[0].coefficient, 0.5);
      EXPECT_EQ(joint.terms[1].coefficient, 0.5);
    }
  }
  // The thumb is not coupled.
  const HandJoint& th1 = shadow.joints[shadow.dofs[find_dof(shadow, "rh_THJ1", "x")].joint];
  ASSERT_EQ(th1.terms.size(), 1u);
  EXPECT_EQ(th1.terms[0].coefficient, 1.0);
}

// ---- kinematics of the real hands -------------------------------------------------------

TEST(KinematicsOnHands, ForwardMatchesTheUrdfChain) {
  for (const std::string& name : shipped_hands()) {
    SCOPED_TRACE(name);
    const Kinematics kin(hand_model(name));
    const HandModel& hand = kin.model();
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const std::vector<double> q = random_q(hand, seed);
      KinematicsState state;
      kin.forward(q.data(), 1, all_fingers(hand), state);
      const auto chain = urdf_chain(name, q);
      for (std::size_t l = 0; l < hand.links.size(); ++l) {
        const Eigen::Isometry3d& expected = chain.at(hand.links[l].name);
        const double* pose = state.link_poses.data() + 12 * l;
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) EXPECT_NEAR(pose[3 * i + j], expected.linear()(i, j), 1e-12);
          EXPECT_NEAR(pose[9 + i], expected.translation()(i), 1e-12) << hand.links[l].name;
        }
      }
      for (std::size_t f = 0; f < hand.fingers.size(); ++f) {
        const HandFinger& finger = hand.fingers[f];
        const Eigen::Vector3d x =
            chain.at(hand.links[finger.link].name) * Eigen::Vector3d(finger.center.data());
        for (int i = 0; i < 3; ++i)
          EXPECT_NEAR(state.contacts[3 * f + i], x(i), 1e-12) << finger.name;
      }
    }
  }
}

TEST(KinematicsOnHands, AllegroIndexTipAtZeroMatchesHandsNumbers) {
  // base -> joint_0.0 at (0, 0.0435, -0.001542), tilted -0.087266 about x; then 0.0164 + 0.054
  // + 0.0384 + 0.0267 along the tilted z to link_3.0_tip.
  const Kinematics kin(hand_model("allegro"));
  std::vector<double> q(kin.q_size(), 0.0);
  q[3] = 1;
  KinematicsState state;
  kin.forward(q.data(), 1, {find_finger(kin.model(), "index", "x")}, state);
  const double length = 0.0164 + 0.054 + 0.0384 + 0.0267, tilt = 0.087266;
  EXPECT_NEAR(state.contacts[0], 0.0, 1e-12);
  EXPECT_NEAR(state.contacts[1], 0.0435 + (length - 0.001) * std::sin(tilt), 1e-9);
  EXPECT_NEAR(state.contacts[2], -0.001542 + (length - 0.001) * std::cos(tilt), 1e-9);
}

TEST(KinematicsOnHands, BackwardMatchesFiniteDifferences) {
  for (const std::string& name : shipped_hands()) {
    SCOPED_TRACE(name);
    const Kinematics kin(hand_model(name));
    const HandModel& hand = kin.model();
    for (std::uint64_t seed = 0; seed < 2; ++seed) {
      const std::vector<double> q = random_q(hand, 100 + seed);
      const std::vector<int> fingers = all_fingers(hand);
      const auto check = testing::check_gradient(
          energy_of(kin, q, fingers, random_vector(hand.spheres.size() * 3, seed),
                    random_vector(fingers.size() * 3, 50 + seed)),
          std::vector<double>(kin.tangent_size(), 0.0), 1e-6);
      EXPECT_LT(check.max_abs_error, 1e-7) << "worst tangent component " << check.worst;
    }
  }
}

TEST(KinematicsOnHands, ContactJacobiansMatchFiniteDifferences) {
  for (const std::string& name : shipped_hands()) {
    SCOPED_TRACE(name);
    const Kinematics kin(hand_model(name));
    const HandModel& hand = kin.model();
    const int T = kin.tangent_size();
    const std::vector<double> q = random_q(hand, 7);
    for (std::size_t f = 0; f < hand.fingers.size(); ++f) {
      std::vector<double> jacobian(3 * T);
      kin.point_jacobian(q.data(), hand.fingers[f].link, hand.fingers[f].center.data(),
                         jacobian.data());
      for (int row = 0; row < 3; ++row) {
        std::vector<double> w(3, 0.0);
        w[row] = 1;
        const auto check = testing::check_gradient(energy_of(kin, q, {static_cast<int>(f)}, {}, w),
                                                   std::vector<double>(T, 0.0));
        for (int t = 0; t < T; ++t) {
          EXPECT_NEAR(jacobian[row * T + t], check.numeric[t], 1e-8)
              << hand.fingers[f].name << " " << row << " " << t;
        }
      }
    }
  }
}

// The palm frame means what hands/README.md says: fingers point along +finger, the index
// finger is on the +thumb side of the ring finger, and flexing the middle finger moves its tip
// towards +normal.
TEST(KinematicsOnHands, PalmFrameAxesMatchTheHand) {
  for (const std::string& name : shipped_hands()) {
    SCOPED_TRACE(name);
    const Kinematics kin(hand_model(name));
    const HandModel& hand = kin.model();
    // Root placed so that the palm frame is the object frame.
    const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, origin[3] = {0, 0, 0};
    std::vector<double> q(kin.q_size(), 0.0);
    for (int j = 0; j < kin.dof_count(); ++j)
      q[7 + j] = std::clamp(0.0, hand.dofs[j].lower, hand.dofs[j].upper);
    kin.root_pose_for_palm(identity, origin, q.data() + 7, q.data());
    const std::vector<std::string> names = finger_names(hand);
    if (std::count(names.begin(), names.end(), "index") +
            std::count(names.begin(), names.end(), "middle") +
            std::count(names.begin(), names.end(), "ring") <
        3) {
      continue;  // the check needs an index, a middle and a ring finger
    }
    const std::vector<int> fingers = find_fingers(hand, {"index", "middle", "ring"}, "x");
    KinematicsState state;
    kin.forward(q.data(), 1, fingers, state);
    const double* index = &state.contacts[0];
    const double* middle = &state.contacts[3];
    const double* ring = &state.contacts[6];
    EXPECT_GT(middle[2], 0.05);             // along the finger direction
    EXPECT_GT(index[1], middle[1] + 0.01);  // thumb side first
    EXPECT_GT(middle[1], ring[1] + 0.01);
    std::vector<double> jacobian(3 * kin.tangent_size());
    kin.point_jacobian(q.data(), hand.fingers[fingers[1]].link,
                       hand.fingers[fingers[1]].center.data(), jacobian.data());
    // Some joint of the middle finger (its flexion) moves the tip along +normal.
    double largest = 0;
    for (int d = 0; d < kin.dof_count(); ++d) largest = std::max(largest, jacobian[6 + d]);
    EXPECT_GT(largest, 0.01);
  }
}

// The seed pose is free of self-collision between spheres of links that are checked
// (not the same link, not an ignored pair), radii padded by the link buffers.
TEST(KinematicsOnHands, SeedPoseHasNoSelfCollision) {
  for (const std::string& name : shipped_hands()) {
    SCOPED_TRACE(name);
    const Kinematics kin(hand_model(name));
    const HandModel& hand = kin.model();
    const std::vector<double> q = seed_pose(hand);
    KinematicsState state;
    kin.forward(q.data(), 1, {}, state);
    std::set<std::array<int, 2>> ignored(hand.ignore_pairs.begin(), hand.ignore_pairs.end());
    for (std::size_t a = 0; a < hand.spheres.size(); ++a) {
      for (std::size_t b = a + 1; b < hand.spheres.size(); ++b) {
        int la = hand.spheres[a].link, lb = hand.spheres[b].link;
        if (la == lb || ignored.count({std::min(la, lb), std::max(la, lb)})) continue;
        const double* xa = &state.spheres[3 * a];
        const double* xb = &state.spheres[3 * b];
        const double distance = std::hypot(xa[0] - xb[0], xa[1] - xb[1], xa[2] - xb[2]);
        const double reach = hand.spheres[a].radius + hand.spheres[b].radius +
                             hand.self_collision_buffer[la] + hand.self_collision_buffer[lb];
        EXPECT_GT(distance, reach) << hand.links[la].name << " / " << hand.links[lb].name;
      }
    }
  }
}

// Time of FK + VJP for 100 Allegro poses, on one thread and on all (printed, not asserted:
// the machine is shared). Stops after 100 repetitions or 0.2 s per setting.
TEST(KinematicsOnHands, AllegroBatchTiming) {
  const Kinematics kin(hand_model("allegro"));
  const int batch = 100, S = kin.sphere_count(), T = kin.tangent_size();
  std::vector<double> q;
  for (int b = 0; b < batch; ++b) {
    const std::vector<double> one = random_q(kin.model(), b);
    q.insert(q.end(), one.begin(), one.end());
  }
  const std::vector<int> fingers = {0, 1};
  const std::vector<double> ds = random_vector(batch * S * 3, 1),
                            dc = random_vector(batch * 2 * 3, 2);
  std::vector<double> grad(batch * T);
  KinematicsState state;
  const int saved = omp_get_max_threads();
  for (const int threads : {1, saved}) {
    omp_set_num_threads(threads);
    double best = 1e30, total = 0;
    int reps = 0;
    for (; reps < 100 && total < 2e5; ++reps) {
      const auto start = std::chrono::steady_clock::now();
      kin.forward(q.data(), batch, fingers, state);
      kin.backward(state, ds.data(), dc.data(), grad.data());
      const double us =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count();
      best = std::min(best, us);
      total += us;
    }
    std::printf(
        "[ timing   ] Allegro FK + VJP, %d poses, %d spheres, %d thread(s): %.1f us per batch "
        "(best of %d)\n",
        batch, S, threads, best, reps);
    RecordProperty("allegro_fk_vjp_100_us_threads_" + std::to_string(threads),
                   std::to_string(best));
  }
  omp_set_num_threads(saved);
  EXPECT_TRUE(std::isfinite(grad[0]));
}

// ---- errors ----------------------------------------------------------------------------------

// A copy of the Allegro files in a fresh folder, with the sidecar edited by `edit` and the
// URDF text replaced by `urdf` when given; returns the error text of loading it ("" if none).
std::string load_error(const std::function<void(Json&)>& edit, const std::string& urdf = "") {
  const std::string dir = testing::make_temp_dir("dexwrench-hand");
  Json sidecar = Json::parse(testing::read_text(hand_path("allegro")));
  edit(sidecar);
  testing::write_text(dir + "/allegro.json", sidecar.dump(1));
  testing::write_text(dir + "/allegro.urdf",
                      urdf.empty() ? testing::read_text(std::string(DEXWRENCH_SOURCE_DIR) +
                                                        "/hands/allegro/allegro.urdf")
                                   : urdf);
  try {
    load_hand(dir + "/allegro.json");
  } catch (const Error& e) {
    std::filesystem::remove_all(dir);
    return e.what();
  }
  std::filesystem::remove_all(dir);
  return "";
}

TEST(HandUrdf, MissingFilesAreNamed) {
  EXPECT_THAT(
      [] { load_hand("/nonexistent/hand.json"); },
      ::testing::ThrowsMessage<Error>(HasSubstr("/nonexistent/hand.json: cannot open file")));
  EXPECT_THAT(load_error([](Json& j) { j["urdf"] = "gone.urdf"; }),
              ::testing::AllOf(HasSubstr("allegro.json: urdf: "),
                               HasSubstr("gone.urdf: cannot open file")));
}

TEST(HandUrdf, BrokenUrdfIsReported) {
  EXPECT_THAT(load_error([](Json&) {}, "<robot name='x'><link name='a'/>"),
              HasSubstr("allegro.urdf: not a valid URDF: "));
  EXPECT_THAT(
      load_error(
          [](Json&) {},
          "<robot name='x'><link name='a'/><link name='b'/>"
          "<joint name='j' type='revolute'><parent link='a'/><child link='b'/></joint></robot>"),
      HasSubstr("allegro.urdf: not a valid URDF: Joint [j] is of type REVOLUTE but it does not "
                "specify limits"));
  // A joint type the kinematics does not model.
  EXPECT_THAT(load_error(
                  [](Json& j) {
                    j["joints"] = Json::array();
                    j.erase("seed");
                  },
                  "<robot name='x'><link name='base_link'/><link name='b'/>"
                  "<joint name='j' type='floating'><parent link='base_link'/><child "
                  "link='b'/></joint></robot>"),
              HasSubstr("<joint name='j'>: joint type not supported"));
}

TEST(HandUrdf, TruncatedUrdfGivesTheLine) {
  const std::string urdf =
      testing::read_text(std::string(DEXWRENCH_SOURCE_DIR) + "/hands/allegro/allegro.urdf").substr(0, 3000);
  int lines = 1;
  for (char c : urdf) lines += c == '\n';
  EXPECT_THAT(load_error([](Json&) {}, urdf),
              ::testing::AllOf(HasSubstr("allegro.urdf: not a valid URDF: line " + std::to_string(lines) + ", column "),
                               HasSubstr("(at the end of the file: is it truncated?)")));
}

TEST(HandUrdf, LinkWithTwoParentsBlamesTheUrdf) {
  // Link 'link_1.0' is also the child of a second joint (from link_5.0).
  std::string urdf = testing::read_text(std::string(DEXWRENCH_SOURCE_DIR) + "/hands/allegro/allegro.urdf");
  const std::string extra =
      "  <joint name='second_parent' type='fixed'><parent link='link_5.0'/><child link='link_1.0'/></joint>\n";
  urdf.insert(urdf.rfind("</robot>"), extra);
  EXPECT_THAT(load_error([](Json&) {}, urdf),
              ::testing::AllOf(HasSubstr("allegro.urdf: line "),
                               HasSubstr("<joint name='second_parent'>: link 'link_1.0' already has a parent joint"),
                               ::testing::Not(HasSubstr("allegro.json"))));
}

TEST(HandUrdf, SidecarNamesThatTheUrdfLacks) {
  EXPECT_THAT(load_error([](Json& j) { j["root_link"] = "palm"; }),
              HasSubstr("allegro.json: root_link: no link 'palm' in allegro.urdf"));
  EXPECT_THAT(
      load_error([](Json& j) { j["fingers"]["index"]["link"] = "link_3.0_tipp"; }),
      HasSubstr("allegro.json: fingers.index.link: no link 'link_3.0_tipp' in allegro.urdf"));
  EXPECT_THAT(load_error([](Json& j) { j["joints"][3] = "joint_33.0"; }),
              HasSubstr("allegro.json: joints[3]: no joint 'joint_33.0' in allegro.urdf"));
  EXPECT_THAT(load_error([](Json& j) { j["joints"][3] = "joint_3.0_tip"; }),
              HasSubstr("joints[3]: joint 'joint_3.0_tip' is fixed in allegro.urdf"));
  EXPECT_THAT(load_error([](Json& j) { j["collision_spheres"]["link_99"] = Json::array(); }),
              HasSubstr("collision_spheres.link_99: no link 'link_99' in allegro.urdf"));
  EXPECT_THAT(load_error([](Json& j) { j["self_collision"]["ignore"][0][1] = "nope"; }),
              HasSubstr("self_collision.ignore[0][1]: no link 'nope'"));
  // A tree below another root: the links of other branches are not part of the hand.
  EXPECT_THAT(load_error([](Json& j) { j["root_link"] = "link_4.0"; }),
              HasSubstr("is not below the root link 'link_4.0'"));
}

TEST(HandUrdf, EveryMovingJointMustBeDriven) {
  EXPECT_THAT(load_error([](Json& j) {
                j["joints"].erase(5);
                j["seed"].erase(5);
              }),
              HasSubstr("<joint name='joint_5.0'>: the joint moves but is driven by nothing"));
  // A coupling rule drives it from another q entry.
  EXPECT_EQ(load_error([](Json& j) {
              j["joints"].erase(5);
              j["seed"].erase(5);
              j["couplings"] = Json::parse(
                  R"([{"joint": "joint_5.0", "terms": {"joint_1.0": 1.0}, "offset": 0.1}])");
            }),
            "");
  EXPECT_THAT(
      load_error([](Json& j) {
        j["couplings"] = Json::parse(R"([{"joint": "joint_5.0", "terms": {"joint_77": 1.0}}])");
      }),
      HasSubstr("couplings[0].terms.joint_77: 'joint_77' is not one of the optimized joints"));
}

TEST(HandUrdf, WrongTypesAndValuesNameTheJsonPath) {
  EXPECT_THAT(load_error([](Json& j) { j["seed"] = "zero"; }),
              HasSubstr("allegro.json: seed: expected an array of 16 numbers, got string"));
  EXPECT_THAT(load_error([](Json& j) { j["seed"][12] = 0.0; }),
              HasSubstr("seed[12]: 0 is outside the limits of joint_12.0 [0.263, 1.396]"));
  EXPECT_THAT(load_error([](Json& j) { j["fingers"]["thumb"]["radius"] = "big"; }),
              HasSubstr("fingers.thumb.radius: expected a number, got string"));
  EXPECT_THAT(
      load_error([](Json& j) {
        j["collision_spheres"]["link_1.0"][2] = {0, 0, 0};
      }),
      HasSubstr(
          "collision_spheres.link_1.0[2]: expected an array of 4 numbers, got an array of 3"));
  EXPECT_THAT(load_error([](Json& j) {
                j["palm"]["thumb"] = {0, 0, 1};
              }),
              HasSubstr("palm: normal, thumb and finger must be orthogonal and right-handed"));
  EXPECT_THAT(load_error([](Json& j) { j["fingres"] = Json::object(); }),
              HasSubstr("allegro.json: fingres: unknown key (expected one of: name, urdf"));
  EXPECT_THAT(load_error([](Json& j) { j.erase("fingers"); }),
              HasSubstr("allegro.json: fingers: missing required key"));
  EXPECT_THAT(load_error([](Json& j) { j["self_collision"]["buffer"]["link_3.0"] = -1; }),
              HasSubstr("self_collision.buffer.link_3.0: expected a number >= 0"));
}

TEST(HandUrdf, UnknownFingerListsTheHandsFingers) {
  EXPECT_THAT(
      [] {
        find_fingers(hand_model("allegro"), {"index", "thumb", "pinky"}, "task.fingers");
      },
      ::testing::ThrowsMessage<Error>(
          ::testing::StrEq("task.fingers[2]: unknown finger 'pinky' for allegro (expected thumb, "
                           "index, middle, ring)")));
}

TEST(HandUrdf, PluginBuildsFromAPipelineBlock) {
  Registry registry;
  plugins::register_hand_urdf(registry);
  const Json block = {{"type", "hand.urdf"}, {"path", hand_path("leap")}};
  const auto source =
      registry.create<HandSource>(nlohmann::json::parse(block.dump()), "pipeline.json: hand");
  EXPECT_EQ(source->load().name, "leap");
  EXPECT_THAT(
      [&] {
        registry.create<HandSource>(nlohmann::json::parse(R"({"type": "hand.urdf"})"),
                                    "pipeline.json: hand");
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("pipeline.json: hand.path: missing required key")));
}

}  // namespace
}  // namespace dexwrench::hands
