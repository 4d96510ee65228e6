// Calibration of the MuJoCo evaluator on cases with known answers, with a two-finger
// gripper (two spheres on prismatic joints facing each other along x), and the MJCF of
// every shipped hand loading and stepping.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "dexwrench/hand_source.h"
#include "dexwrench/registry.h"
#include "test_util.h"
#include "close_exported.h"
#include "mjcf_scene.h"
#include "mujoco_evaluator.h"

namespace dexwrench::plugins {
void register_hand_urdf(Registry& registry);
void register_objects(Registry& registry);
}  // namespace dexwrench::plugins

namespace dexwrench::mujoco_eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
using testing::make_temp_dir;
using testing::run_command;
using testing::write_text;

// Fingers start at x = -/+0.06 and move inward by q (metres) along x.
HandModel gripper() {
  HandModel h;
  h.name = "gripper";
  h.links = {{"base", -1}, {"left", 0}, {"right", 1}};
  HandJoint left{"left", JointType::kPrismatic, 0, 1, {}, {1, 0, 0}, {{0, 1}}, 0};
  left.origin.translation = {-0.06, 0, 0};
  HandJoint right{"right", JointType::kPrismatic, 0, 2, {}, {-1, 0, 0}, {{1, 1}}, 0};
  right.origin.translation = {0.06, 0, 0};
  h.joints = {left, right};
  h.dofs = {{"left", 0, -0.03, 0.06}, {"right", 1, -0.03, 0.06}};
  h.seed = {0, 0};
  h.spheres = {{1, {0, 0, 0}, 0.01}, {2, {0, 0, 0}, 0.01}};
  h.fingers = {{"thumb", 1, {0, 0, 0}, 0.01}, {"index", 2, {0, 0, 0}, 0.01}};
  h.palm.link = 0;
  h.palm.pose.rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  return h;
}

// A box of side 4 cm (or a knob of radius 2 cm) at the origin as convex pieces.
TriangleMesh box_mesh(bool cylinder) {
  TriangleMesh mesh;
  mesh.name = cylinder ? "knob" : "box";
  ConvexPiece piece;
  if (cylinder) {
    for (int i = 0; i < 32; ++i)
      for (double z : {-0.015, 0.015}) {
        const double a = 2 * kPi * i / 32;
        piece.vertices.insert(piece.vertices.end(), {0.02 * std::cos(a), 0.02 * std::sin(a), z});
      }
  } else {
    for (int i = 0; i < 8; ++i)
      piece.vertices.insert(piece.vertices.end(), {i & 1 ? 0.02 : -0.02, i & 2 ? 0.02 : -0.02, i & 4 ? 0.02 : -0.02});
  }
  mesh.vertices = piece.vertices;
  mesh.pieces = {piece};
  return mesh;
}

// A pose: identity root; fingers at `grasp`, commanded to `squeeze`.
struct Pose {
  std::vector<double> grasp, squeeze;
  Pose(double left, double right, double left_squeeze, double right_squeeze)
      : grasp{0, 0, 0, 1, 0, 0, 0, left, right}, squeeze{0, 0, 0, 1, 0, 0, 0, left_squeeze, right_squeeze} {}
};

SceneSettings gripper_settings() {
  SceneSettings s;
  s.kp = 200;  // N/m: 1 cm of squeeze presses with 2 N
  s.force_limit = 5;
  return s;
}

TestSettings tests_of(const std::string& protocol, double force, double torque) {
  TestSettings t;
  t.protocol = protocol;
  t.force = force;
  t.torque = torque;
  t.threads = 1;
  return t;
}

// Under the first protocol (the load from the first step), pregrasp = grasp.
PoseOutcome evaluate_one(const EvalScene& scene, const Pose& pose, double force, double torque,
                         const std::string& protocol = "immediate") {
  const MujocoEvaluator evaluator(gripper_settings(), tests_of(protocol, force, torque));
  const EvalPoses poses{pose.grasp.data(), pose.grasp.data(), pose.squeeze.data(), 1};
  return evaluator.evaluate(scene, poses)[0];
}

// A pose that closes from `pregrasp` (both fingers at that opening).
PoseOutcome evaluate_closing(const EvalScene& scene, double pregrasp, const Pose& pose, const TestSettings& t) {
  const MujocoEvaluator evaluator(gripper_settings(), t);
  const std::vector<double> open{0, 0, 0, 1, 0, 0, 0, pregrasp, pregrasp};
  return evaluator.evaluate(scene, {open.data(), pose.grasp.data(), pose.squeeze.data(), 1})[0];
}

// Fingers touch the 4 cm box at q = 0.03 (sphere radius 1 cm).
const Pose kPinch(0.03, 0.03, 0.04, 0.04);
const Pose kApart(-0.02, -0.02, -0.02, -0.02);
const Pose kLeftOnly(0.03, -0.02, 0.04, -0.02);

TEST(MujocoEvaluator, NoContactFailsEveryForceClosureTest) {
  const HandModel hand = gripper();
  const TriangleMesh box = box_mesh(false);
  const EvalScene scene{hand, box, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
  const PoseOutcome out = evaluate_one(scene, kApart, 0.5, 0);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, "force +x");
  EXPECT_GT(out.translation, 0.02);
}

TEST(MujocoEvaluator, OneSidedPinchFailsUnderAForcePushingItAway) {
  const HandModel hand = gripper();
  const TriangleMesh box = box_mesh(false);
  // w_t = -x: the hand should push towards -x; the load (+x) pushes the box off the left finger.
  const EvalScene scene{hand, box, make_tws({-1, 0, 0, 0, 0, 0}, 15), {0.5, 0}, {}};
  const PoseOutcome out = evaluate_one(scene, kLeftOnly, 0.5, 0);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, "task wrench");
}

TEST(MujocoEvaluator, TwoSidedPinchHoldsASmallForceAndFailsALargeOne) {
  const HandModel hand = gripper();
  const TriangleMesh box = box_mesh(false);
  const EvalScene scene{hand, box, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
  // Friction holds 2 fingers x 0.5 x 2 N = 2 N sideways.
  const PoseOutcome small = evaluate_one(scene, kPinch, 0.5, 0);
  EXPECT_TRUE(small.success) << small.failure;
  EXPECT_LT(small.translation, 0.005);
  const PoseOutcome large = evaluate_one(scene, kPinch, 20, 0);
  EXPECT_FALSE(large.success);
}

TEST(MujocoEvaluator, KnobTurnsWhenNothingTouchesItAndHoldsWhenPinched) {
  const HandModel hand = gripper();
  const TriangleMesh knob = box_mesh(true);
  Articulation hinge;
  hinge.type = "hinge";
  const EvalScene scene{hand, knob, make_tws({0, 0, 0, 0, 0, 1}, 15), {0.5, 0}, hinge};
  const PoseOutcome free_knob = evaluate_one(scene, kApart, 0, 0.01);
  EXPECT_FALSE(free_knob.success);
  EXPECT_GT(free_knob.rotation, 0.26);
  // Pinched at r = 2 cm: friction resists 2 x 0.5 x 2 N x 0.02 m = 0.04 N m.
  const Pose pinch(0.04, 0.04, 0.05, 0.05);
  EXPECT_TRUE(evaluate_one(scene, pinch, 0, 0.01).success);
  EXPECT_FALSE(evaluate_one(scene, pinch, 0, 0.5).success);
}

TEST(MujocoEvaluator, PenetrationDeeperThanTheLimitFailsBeforeAnyTest) {
  const HandModel hand = gripper();
  const TriangleMesh box = box_mesh(false);
  const EvalScene scene{hand, box, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
  const PoseOutcome out = evaluate_one(scene, Pose(0.05, 0.05, 0.05, 0.05), 0.5, 0);
  EXPECT_FALSE(out.success);
  EXPECT_EQ(out.failure, "penetration");
  EXPECT_NEAR(out.penetration, 0.02, 2e-3);
}

TEST(MujocoEvaluator, FixedPiecesStayAndASlideGivesWayOnlyAgainstTheTask) {
  const HandModel hand = gripper();
  TriangleMesh button = box_mesh(false);
  ConvexPiece panel;
  for (int i = 0; i < 8; ++i)
    panel.vertices.insert(panel.vertices.end(), {i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? -0.02 : -0.03});
  panel.fixed = true;
  button.pieces.push_back(panel);
  Articulation slide;
  slide.type = "slide";
  slide.axis = {0, 0, -1};  // pressing moves it down
  const EvalScene scene{hand, button, make_tws({0, 0, -1, 0, 0, 0}, 15), {0.5, 0}, slide};
  // Nothing presses: the resisting force pushes the button up (against the task).
  EXPECT_FALSE(evaluate_one(scene, kApart, 1.0, 0).success);
  EXPECT_TRUE(evaluate_one(scene, kPinch, 0.5, 0).success);
}

// The gripper and the 4 cm box under a force-closure task.
class GripperBox : public ::testing::Test {
 protected:
  const HandModel hand = gripper();
  const TriangleMesh box = box_mesh(false);
  const EvalScene scene{hand, box, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
};

TEST_F(GripperBox, CommunityProtocolClosesFromThePregraspAndHoldsTenTimesTheMass) {
  // From 2 cm open, through the touching pose, to 1 cm of squeeze: 10 x 0.1 kg = 1 N in
  // each of six directions is held, 20 N is not.
  const PoseOutcome held = evaluate_closing(scene, 0.01, kPinch, tests_of("auto", 0, 0));
  EXPECT_TRUE(held.success) << held.failure;
  EXPECT_LT(held.translation, 0.01);  // the welded root gives a little
  const PoseOutcome dropped = evaluate_closing(scene, 0.01, kPinch, tests_of("community", 20, 0));
  EXPECT_FALSE(dropped.success);
  EXPECT_THAT(dropped.failure, ::testing::StartsWith("force "));
}

TEST_F(GripperBox, AGripThatPushesTheObjectAwayFailsBeforeAnyLoad) {
  // One finger closes 4 cm past the touching pose, the other stays away: the box flies off.
  const Pose shove(0.03, -0.02, 0.07, -0.02);
  for (const char* protocol : {"community", "settled"}) {
    SCOPED_TRACE(protocol);
    const PoseOutcome out = evaluate_closing(scene, -0.02, shove, tests_of(protocol, 1e-6, 0));
    EXPECT_FALSE(out.success);
    EXPECT_EQ(out.failure, "grip");
  }
}

TEST_F(GripperBox, ASimulationThatBlowsUpFailsInsteadOfBeingReset) {
  // 1e15 N on 0.1 kg: MuJoCo meets a huge acceleration and resets the state to rest (the
  // object back at the origin, the load cleared), which used to count as held. Its warning
  // goes to the pose's log, not to a MUJOCO_LOG.TXT in the current folder.
  std::filesystem::remove("MUJOCO_LOG.TXT");
  for (const char* protocol : {"community", "immediate"}) {
    SCOPED_TRACE(protocol);
    const PoseOutcome out = evaluate_closing(scene, 0.03, kPinch, tests_of(protocol, 1e15, 0));
    EXPECT_FALSE(out.success);
    EXPECT_EQ(out.failure, "unstable");
    EXPECT_THAT(out.log, ::testing::HasSubstr("QACC"));
  }
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
  // The same pinch under a load it holds leaves no warning behind.
  EXPECT_EQ(evaluate_closing(scene, 0.03, kPinch, tests_of("community", 0.5, 0)).log, "");
}

// The cull of sphere - piece pairs that cannot touch changes nothing: a 20 cm plank pinched
// in its middle, with two more spheres on the gripper's base 2 cm off the plank's faces
// (inside its bounding sphere, so MuJoCo's own test lets them through to the convex
// collider, and outside its box, so the cull drops them). Bit for bit the same outcome.
TEST(MujocoEvaluator, CullingPairsThatCannotTouchChangesNothing) {
  HandModel hand = gripper();
  hand.spheres.push_back({0, {0, 0, 0.05}, 0.01});
  hand.spheres.push_back({0, {0, 0, -0.05}, 0.01});
  TriangleMesh plank;
  plank.name = "plank";
  ConvexPiece piece;
  for (int i = 0; i < 8; ++i)
    piece.vertices.insert(piece.vertices.end(), {i & 1 ? 0.02 : -0.02, i & 2 ? 0.1 : -0.1, i & 4 ? 0.02 : -0.02});
  plank.vertices = piece.vertices;
  plank.pieces = {piece};
  const EvalScene scene{hand, plank, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
  const std::vector<double> open{0, 0, 0, 1, 0, 0, 0, 0.01, 0.01};
  for (const Pose& pose : {kPinch, kLeftOnly, Pose(0.03, 0.03, 0.05, 0.035)}) {
    std::vector<PoseOutcome> out;
    for (bool cull : {false, true}) {
      TestSettings t = tests_of("community", 0, 0);
      t.cull = cull;
      out.push_back(MujocoEvaluator(gripper_settings(), t).evaluate(scene, {open.data(), pose.grasp.data(), pose.squeeze.data(), 1})[0]);
    }
    EXPECT_EQ(out[0].success, out[1].success);
    EXPECT_EQ(out[0].failure, out[1].failure);
    EXPECT_EQ(out[0].translation, out[1].translation);
    EXPECT_EQ(out[0].rotation, out[1].rotation);
    EXPECT_EQ(out[0].penetration, out[1].penetration);
    EXPECT_GT(out[0].translation, 0.0);  // something moved: the comparison means something
  }
}

// Re-runs an exported scene by what its MJCF says, with none of the evaluator's code:
// key "pregrasp", its commands moved in 10 equal stages to the grasp pose's joints and then
// to key "grasp"'s commands, then each load from that state. Returns the largest
// displacement of body "object" seen at the checks, or -1 if a load moved it too far.
double rerun_exported(const std::string& xml, int phase_steps, int load_steps, double force, double limit) {
  const std::string path = make_temp_dir("dw-export") + "/scene.xml";
  write_text(path, xml);
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  EXPECT_NE(m, nullptr) << error;
  if (!m) return -2;
  mjData* d = mj_makeData(m);
  mjData* settled = mj_makeData(m);
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  close_exported(m, d, phase_steps);
  mj_copyData(settled, m, d);
  double largest = 0;
  for (int dir = 0; dir < 6 && largest >= 0; ++dir) {
    mj_copyData(d, m, settled);
    d->xfrc_applied[6 * object + dir / 2] = (dir % 2 ? -1 : 1) * force;
    for (int s = 0; s < load_steps && largest >= 0; s += 50) {
      for (int k = 0; k < 50; ++k) mj_step(m, d);
      const double moved = mju_norm3(d->xpos + 3 * object);
      largest = moved > limit ? -1 : std::max(largest, moved);
    }
  }
  mj_deleteData(settled);
  mj_deleteData(d);
  mj_deleteModel(m);
  return largest;
}

TEST_F(GripperBox, TheExportedSceneIsTheEvaluatedOne) {
  const MujocoEvaluator evaluator(gripper_settings(), tests_of("community", 0, 0));
  const std::vector<double> open{0, 0, 0, 1, 0, 0, 0, 0.01, 0.02};
  for (const Pose& pose : {kPinch, Pose(0.03, 0.03, 0.035, 0.045)}) {
    const EvalPoses one{open.data(), pose.grasp.data(), pose.squeeze.data(), 1};
    const PoseOutcome out = evaluator.evaluate(scene, one)[0];
    ASSERT_TRUE(out.success) << out.failure;
    const std::string xml = evaluator.export_scene(scene, one);
    EXPECT_THAT(xml, ::testing::HasSubstr("protocol community"));
    EXPECT_THAT(xml, ::testing::HasSubstr("<weld body1=\"hand:mocap\""));
    EXPECT_NEAR(rerun_exported(xml, 100, 500, 1.0, 0.05), out.translation, 1e-9);
  }
}

TEST_F(GripperBox, TheIndependentCheckAgreesOnHeldAndDroppedScenes) {
  const MujocoEvaluator evaluator(gripper_settings(), tests_of("community", 0, 0));
  const std::string dir = make_temp_dir("dw-check");
  const std::vector<double> open{0, 0, 0, 1, 0, 0, 0, 0.02, 0.02};
  for (const auto& [name, pose] : {std::pair{"held", kPinch}, std::pair{"apart", kApart}, std::pair{"one", kLeftOnly}}) {
    const EvalPoses one{pose.grasp.data(), pose.grasp.data(), pose.squeeze.data(), 1};
    write_text(dir + "/" + name + ".xml", evaluator.export_scene(scene, one));
  }
  const std::string check = std::string(DEXWRENCH_BINARY_DIR) + "/dexwrench_mjcf_check ";
  const auto held = run_command(check + dir + "/held.xml");
  EXPECT_EQ(held.exit_code, 0) << held.output;
  EXPECT_THAT(held.output, ::testing::HasSubstr("held 1 of 1"));
  const auto dropped = run_command(check + dir + "/apart.xml " + dir + "/one.xml");
  EXPECT_NE(dropped.exit_code, 0);
  EXPECT_THAT(dropped.output, ::testing::HasSubstr("held 0 of 2"));
}

// Every hand in hands/ (name and model).
std::vector<std::pair<std::string, HandModel>> shipped_hands() {
  Registry registry;
  plugins::register_hand_urdf(registry);
  std::vector<std::pair<std::string, HandModel>> out;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(DEXWRENCH_SOURCE_DIR) + "/hands")) {
    const std::string name = entry.path().filename().string();
    const std::string file = entry.path().string() + "/" + name + ".json";
    if (!std::filesystem::exists(file)) continue;
    out.emplace_back(name, registry.create<HandSource>(nlohmann::json{{"type", "hand.urdf"}, {"path", file}}, "test")->load());
  }
  return out;
}

TEST(MujocoEvaluator, EveryShippedHandLoadsStepsAndExports) {
  const TriangleMesh box = box_mesh(false);
  int hands = 0;
  for (const auto& [name, hand] : shipped_hands()) {
    SCOPED_TRACE(name);
    const EvalScene scene{hand, box, make_tws({0, 0, 1, 0, 0, 0}, 30), {0.5, 0}, {}};
    std::vector<double> q(hand.q_size(), 0.0);
    q[2] = 0.3;  // well above the box
    q[3] = 1;
    for (int j = 0; j < hand.dof_count(); ++j) q[7 + j] = hand.seed[j];
    const MujocoEvaluator evaluator(SceneSettings{}, TestSettings{});
    const EvalPoses poses{q.data(), q.data(), q.data(), 1};
    const std::string xml = evaluator.export_scene(scene, poses);
    EXPECT_THAT(xml, ::testing::HasSubstr("<key name=\"grasp\""));
    EXPECT_THAT(xml, ::testing::HasSubstr("<key name=\"pregrasp\""));
    const PoseOutcome out = evaluator.evaluate(scene, poses)[0];
    EXPECT_FALSE(out.success);  // nothing holds the box against the task load
    EXPECT_EQ(out.penetration, 0.0);
    ++hands;
  }
  EXPECT_GE(hands, 3);
}

// An exported scene holds a pose of every shipped hand as the hand model gives it: stepped
// with its own commands and nothing to touch, each joint stays at the model's value, the
// coupled ones (Shadow's J1 and J2) included, even with the two dofs of a pair apart.
TEST(MujocoEvaluator, EveryShippedHandHoldsItsPoseInTheExportedScene) {
  const TriangleMesh box = box_mesh(false);
  const std::string dir = dexwrench::testing::make_temp_dir("dw-hold");
  int hands = 0, coupled = 0;
  for (const auto& [name, hand] : shipped_hands()) {
    SCOPED_TRACE(name);
    const EvalScene scene{hand, box, make_tws({1, 0, 0, 0, 0, 0}, 180), {0.5, 0}, {}};
    std::vector<double> q(hand.q_size(), 0.0);
    q[2] = 0.5;  // far above the box
    q[3] = 1;
    for (int j = 0; j < hand.dof_count(); ++j)
      q[7 + j] = hand.dofs[j].lower + (hand.dofs[j].upper - hand.dofs[j].lower) * (j % 2 ? 0.7 : 0.3);
    const MujocoEvaluator evaluator(SceneSettings{}, TestSettings{});
    const std::string path = dir + "/" + name + ".xml";
    dexwrench::testing::write_text(path, evaluator.export_scene(scene, {q.data(), q.data(), q.data(), 1}));
    char error[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    ASSERT_NE(m, nullptr) << error;
    mjData* d = mj_makeData(m);
    mj_resetDataKeyframe(m, d, 0);
    for (int s = 0; s < 250; ++s) mj_step(m, d);
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      const HandJoint& joint = hand.joints[j];
      if (joint.type == JointType::kFixed) continue;
      const int id = mj_name2id(m, mjOBJ_JOINT, ("hand:" + joint.name).c_str());
      ASSERT_GE(id, 0) << joint.name;
      double value = joint.offset;
      for (const JointTerm& t : joint.terms) value += t.coefficient * q[7 + t.dof];
      EXPECT_NEAR(d->qpos[m->jnt_qposadr[id]], value, 2e-3) << joint.name;
      coupled += joint.terms.size() > 1;
    }
    mj_deleteData(d);
    mj_deleteModel(m);
    ++hands;
  }
  EXPECT_GE(hands, 3);
  EXPECT_GT(coupled, 0);  // the check covered coupled joints
}

TEST(MujocoEvaluator, QuaternionOfRotation) {
  // 90 degrees about z.
  const auto q = quaternion_of({0, -1, 0, 1, 0, 0, 0, 0, 1});
  EXPECT_NEAR(q[0], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-12);
  // 180 degrees about x (trace -1).
  const auto p = quaternion_of({1, 0, 0, 0, -1, 0, 0, 0, -1});
  EXPECT_NEAR(std::abs(p[1]), 1, 1e-12);
}

}  // namespace
}  // namespace dexwrench::mujoco_eval
