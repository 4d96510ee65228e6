#include "dexwrench/hand.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>

#include "dexwrench/error.h"
#include "test_hand.h"

namespace dexwrench {
namespace {

using ::testing::HasSubstr;

// The message of the Error that `check_hand` raises for a model edited by `edit`.
std::string check_error(const std::function<void(HandModel&)>& edit) {
  HandModel hand = testing::make_test_hand();
  edit(hand);
  try {
    check_hand(hand, "hand.json:");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(HandModel, TestHandIsConsistent) {
  const HandModel hand = testing::make_test_hand();
  EXPECT_NO_THROW(check_hand(hand, "hand.json:"));
  EXPECT_EQ(hand.dof_count(), 4);
  EXPECT_EQ(hand.q_size(), 11);
  EXPECT_EQ(hand.tangent_size(), 10);
}

TEST(HandModel, CheckRejectsBrokenTrees) {
  EXPECT_THAT(check_error([](HandModel& h) { h.links.clear(); }), HasSubstr("no links"));
  EXPECT_THAT(check_error([](HandModel& h) { h.joints.pop_back(); }),
              HasSubstr("expected 5 joints"));
  EXPECT_THAT(check_error([](HandModel& h) { h.joints[2].child_link = 4; }),
              HasSubstr("hand.json: joints[2] (tip): child link must be 3"));
  EXPECT_THAT(check_error([](HandModel& h) { h.joints[1].parent_link = 3; }),
              HasSubstr("parent link must come before the child"));
  EXPECT_THAT(check_error([](HandModel& h) { h.links[3].name = "l1"; }),
              HasSubstr("links[3]: link 'l1' appears twice"));
}

TEST(HandModel, CheckRejectsBadNumbers) {
  EXPECT_THAT(check_error([](HandModel& h) {
                h.joints[0].axis = {0, 0, 2};
              }),
              HasSubstr("joints[0] (a): axis must be a unit vector"));
  EXPECT_THAT(check_error([](HandModel& h) { h.joints[0].origin.rotation[0] = 2; }),
              HasSubstr("origin is not a finite rigid transform"));
  EXPECT_THAT(check_error([](HandModel& h) { h.joints[0].terms[0].dof = 9; }),
              HasSubstr("dof 9 out of range [0, 4)"));
  EXPECT_THAT(check_error([](HandModel& h) {
                h.joints[2].terms = {{0, 1.0}};
              }),
              HasSubstr("a fixed joint takes no value rule"));
  EXPECT_THAT(check_error([](HandModel& h) { h.dofs[0].lower = 2; }),
              HasSubstr("dofs[0] (a): limits must satisfy lower <= upper, got [2, 1]"));
  EXPECT_THAT(check_error([](HandModel& h) { h.seed[3] = 2; }),
              HasSubstr("seed[3]: 2 is outside the limits of c [0, 1.5]"));
  EXPECT_THAT(check_error([](HandModel& h) { h.seed.pop_back(); }),
              HasSubstr("seed: expected 4 values"));
  EXPECT_THAT(check_error([](HandModel& h) { h.spheres[1].radius = 0; }),
              HasSubstr("spheres[1]: needs a finite centre and a radius > 0"));
  EXPECT_THAT(check_error([](HandModel& h) { h.fingers[1].link = 6; }),
              HasSubstr("fingers[1] (index): link index 6 out of range [0, 6)"));
  EXPECT_THAT(
      check_error([](HandModel& h) { h.palm.pose.rotation = {1, 0, 0, 0, 1, 0, 0, 0, -1}; }),
      HasSubstr("palm: the axes (normal, thumb, finger) must be orthonormal and right-handed"));
  EXPECT_THAT(check_error([](HandModel& h) {
                h.ignore_pairs.push_back({2, 2});
              }),
              HasSubstr("ignore_pairs[2]: expected two different links"));
  EXPECT_THAT(check_error([](HandModel& h) { h.self_collision_buffer.pop_back(); }),
              HasSubstr("expected one value per link (6), got 5"));
  EXPECT_THAT(check_error([](HandModel& h) { h.dof_groups[0].dofs.pop_back(); }),
              HasSubstr("dof_groups: dof c is in no group"));
}

TEST(HandModel, FindFingerNamesTheValidFingers) {
  HandModel hand = testing::make_test_hand();
  EXPECT_EQ(find_finger(hand, "index", "task.fingers[0]"), 1);
  try {
    find_fingers(hand, {"thumb", "index", "pinky"}, "task.fingers");
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "task.fingers[2]: unknown finger 'pinky' for testhand (expected thumb, index)");
  }
  EXPECT_THAT(
      [&] {
        find_fingers(hand, {"index", "index"}, "task.fingers");
      },
      ::testing::ThrowsMessage<Error>(
          HasSubstr("task.fingers[1]: finger 'index' is listed twice")));
  EXPECT_EQ(find_fingers(hand, {"index", "thumb"}, "task.fingers"), (std::vector<int>{1, 0}));
  EXPECT_EQ(finger_names(hand), (std::vector<std::string>{"thumb", "index"}));
}

TEST(HandModel, FindLinkAndDof) {
  HandModel hand = testing::make_test_hand();
  EXPECT_EQ(find_link(hand, "l4", "x"), 4);
  EXPECT_EQ(find_dof(hand, "slide", "x"), 1);
  EXPECT_THAT([&] { find_link(hand, "l9", "energy.links[0]"); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("energy.links[0]: unknown link 'l9' for testhand")));
  EXPECT_THAT([&] { find_dof(hand, "tip", "init.joints"); },
              ::testing::ThrowsMessage<Error>(HasSubstr(
                  "init.joints: unknown joint 'tip' for testhand (expected a, slide, b, c)")));
}

TEST(HandModel, SeedPoseIsIdentityRootAndSeedJoints) {
  const HandModel hand = testing::make_test_hand();
  EXPECT_EQ(seed_pose(hand), (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 0.0, 0.01, 0.2, 0.3}));
  EXPECT_STREQ(joint_type_name(JointType::kPrismatic), "prismatic");
}

}  // namespace
}  // namespace dexwrench
