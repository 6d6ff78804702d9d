// State-dependent checks of stance edits, pickups and releases through the hold brain.
#include <gtest/gtest.h>

#include "server/core/hold_brain.hpp"
#include "server/core/stance_edit.hpp"
#include "tests/server/core/fake_world.hpp"

namespace corniche::core {
namespace {

class StanceEdit : public ::testing::Test {
 protected:
  void SetUp() override { start(testing::make_scene()); }
  // A hold brain on a fake plant in `scene`.
  void start(std::shared_ptr<scene::Scene> scene) {
    scene_ = std::move(scene);
    plant_ = std::make_unique<testing::FakePlant>(*scene_);
    brain_ = std::make_unique<HoldBrain>(scene_, plant_->layout().surface_names);
    plant_->measure(state_);
    brain_->reset(state_);
  }
  Reply apply(const Command& c) { return brain_->apply(c, 42, state_); }
  static Command move(int index, const std::string& surface, Eigen::Vector3d p) {
    Command c;
    c.kind = CommandKind::MoveContact;
    c.stance_index = index;
    c.robot_surface = surface;
    c.pose.position = p;
    return c;
  }
  std::shared_ptr<scene::Scene> scene_;
  std::unique_ptr<testing::FakePlant> plant_;
  std::unique_ptr<HoldBrain> brain_;
  PlantState state_;
};

TEST_F(StanceEdit, MoveContactChangesOnlyThatContact) {
  const auto before = brain_->stances();
  const Reply r = apply(move(3, "left_sole", Eigen::Vector3d(0.35, 0.15, 0.0)));
  ASSERT_TRUE(r.accepted()) << r.message;
  EXPECT_EQ(r.step, 42u);
  const auto after = brain_->stances();
  EXPECT_GT(after->revision, before->revision);
  EXPECT_EQ(after->stances[3].contacts[0].pose.position, Eigen::Vector3d(0.35, 0.15, 0.0));
  EXPECT_EQ(after->stances[3].contacts[1].pose.position,
            before->stances[3].contacts[1].pose.position);
  EXPECT_EQ(after->stances[2].contacts[0].pose.position,
            before->stances[2].contacts[0].pose.position);
}

TEST_F(StanceEdit, EachBadEditIsRejectedWithItsCodeAndChangesNothing) {
  const auto before = brain_->stances();
  struct Case {
    Command c;
    ReplyCode code;
    std::string field;
  };
  std::vector<Case> cases;
  cases.push_back({move(9, "left_sole", {0.3, 0.1, 0}), ReplyCode::UnknownStance, "stance_index"});
  cases.push_back({move(0, "left_sole", {0.0, 0.1, 0}), ReplyCode::StanceLocked, "stance_index"});
  cases.push_back({move(3, "nose", {0.3, 0.1, 0}), ReplyCode::UnknownSurface, "robot_surface"});
  cases.push_back({move(3, "left_sole", {0.3, 0.1, 0.25}), ReplyCode::ContactOffSurface, "pose"});
  cases.push_back({move(3, "left_sole", {2.5, 0.1, 0}), ReplyCode::Infeasible, "pose"});
  Command unknown_env = move(3, "left_sole", {0.3, 0.1, 0});
  unknown_env.environment_surface = "lava";
  cases.push_back({unknown_env, ReplyCode::UnknownSurface, "environment_surface"});
  Command label;
  label.kind = CommandKind::DeleteStance;
  label.stance_label = "nope";
  cases.push_back({label, ReplyCode::UnknownStance, "stance_label"});
  Command bad_robot;
  bad_robot.kind = CommandKind::UpdateStance;
  bad_robot.stance_index = 2;
  bad_robot.stance = scene_->stances[2];
  bad_robot.stance.contacts[0].robot_surface = "tail";
  cases.push_back({bad_robot, ReplyCode::UnknownSurface, "stance.contacts[0].robot_surface"});
  Command pick;
  pick.kind = CommandKind::Pickup;
  pick.object = "ghost";
  cases.push_back({pick, ReplyCode::UnknownObject, "object"});
  pick.object = "far_box";
  cases.push_back({pick, ReplyCode::OutOfReach, "object"});
  Command rel;
  rel.kind = CommandKind::Release;
  cases.push_back({rel, ReplyCode::WrongState, "object"});
  for (const Case& k : cases) {
    const Reply r = apply(k.c);
    EXPECT_EQ(r.code, k.code) << to_string(k.c.kind) << ": " << r.message;
    EXPECT_EQ(r.field, k.field) << r.message;
    EXPECT_FALSE(r.message.empty());
  }
  EXPECT_EQ(brain_->stances(), before);  // the very same sequence object: nothing changed
}

TEST_F(StanceEdit, InsertDeleteAndTiming) {
  Command ins;
  ins.kind = CommandKind::InsertStance;
  ins.stance_index = 5;  // append
  ins.stance = scene_->stances[4];
  ins.stance.label = "extra";
  ASSERT_TRUE(apply(ins).accepted());
  EXPECT_EQ(brain_->stances()->stances.size(), 6u);
  EXPECT_EQ(brain_->stances()->stances[5].label, "extra");
  Command t;
  t.kind = CommandKind::SetTiming;
  t.stance_label = "extra";
  t.duration = 1.25;
  ASSERT_TRUE(apply(t).accepted());
  EXPECT_EQ(*brain_->stances()->stances[5].duration, 1.25);
  Command del;
  del.kind = CommandKind::DeleteStance;
  del.stance_index = 2;
  ASSERT_TRUE(apply(del).accepted());
  EXPECT_EQ(brain_->stances()->stances.size(), 5u);
  EXPECT_EQ(brain_->stances()->stances[2].label, "s3");
}

// A regular walk as the scene generator lays it out (start, then for each step a single support
// and the double support with the swing foot placed): 0 {R0 L0}, 1 {L0}, 2 {R1 L0}, 3 {R1},
// 4 {L2 R1}, 5 {L2}, 6 {R2 L2}. Every transition makes or releases one contact.
class WalkEdit : public StanceEdit {
 protected:
  void SetUp() override {
    auto walk_scene = testing::make_scene();
    using testing::sole;
    const auto L = [](double x) { return sole("left_sole", x, 0.1); };
    const auto R = [](double x) { return sole("right_sole", x, -0.1); };
    walk_scene->stances.clear();
    const std::vector<std::vector<scene::Contact>> walk = {
        {R(0.0), L(0.0)}, {L(0.0)}, {R(0.2), L(0.0)}, {R(0.2)},
        {L(0.4), R(0.2)}, {L(0.4)}, {R(0.4), L(0.4)}};
    for (std::size_t i = 0; i < walk.size(); ++i) {
      scene::Stance st;
      st.label = "w" + std::to_string(i);
      st.contacts = walk[i];
      walk_scene->stances.push_back(st);
    }
    start(std::move(walk_scene));
  }
  const std::vector<scene::Stance>& stances() const { return brain_->stances()->stances; }
  // Position of `surface` in stance i, or NaN when the stance has no such contact.
  Eigen::Vector3d at(std::size_t i, const std::string& surface) const {
    for (const auto& k : stances()[i].contacts)
      if (k.robot_surface == surface) return k.pose.position;
    return Eigen::Vector3d::Constant(std::nan(""));
  }
  // Contacts made or released from stance i-1 to i, counted by hand from the positions.
  int changes(std::size_t i) const {
    int n = 0;
    for (const char* f : {"left_sole", "right_sole"}) {
      const Eigen::Vector3d a = at(i - 1, f), b = at(i, f);
      const bool ha = !a.hasNaN(), hb = !b.hasNaN();
      if (ha && hb)
        n += (a - b).norm() > 1e-12 ? 2 : 0;
      else
        n += ha != hb ? 1 : 0;
    }
    return n;
  }
  static Command insert(int index, std::vector<scene::Contact> contacts) {
    Command c;
    c.kind = CommandKind::InsertStance;
    c.stance_index = index;
    c.stance.contacts = std::move(contacts);
    return c;
  }
};

TEST_F(WalkEdit, MovingAHeldFootMovesItsPlacementInEveryStanceHoldingIt) {
  // the left foot of the last stance was placed at stance 4 and stayed put in 5 and 6
  const Eigen::Vector3d to(0.45, 0.13, 0.0);
  const Reply r = apply(move(6, "left_sole", to));
  ASSERT_TRUE(r.accepted()) << r.message;
  for (std::size_t i : {4u, 5u, 6u}) EXPECT_EQ(at(i, "left_sole"), to) << "stance " << i;
  EXPECT_EQ(at(2, "left_sole"), Eigen::Vector3d(0.0, 0.1, 0.0));  // the earlier placement
  EXPECT_EQ(at(6, "right_sole"), Eigen::Vector3d(0.4, -0.1, 0.0));
  for (std::size_t i = 1; i < stances().size(); ++i) EXPECT_EQ(changes(i), 1) << "into " << i;
}

TEST_F(WalkEdit, MovingAPlacementMadeInALockedStanceIsRejected) {
  // the left foot of stance 2 is the one of stance 0, which the robot stands on
  const auto before = brain_->stances();
  const Reply r = apply(move(2, "left_sole", {0.05, 0.1, 0.0}));
  EXPECT_EQ(r.code, ReplyCode::StanceLocked) << r.message;
  EXPECT_EQ(r.field, "stance_index");
  EXPECT_NE(r.message.find("stance 0"), std::string::npos) << r.message;
  EXPECT_EQ(brain_->stances(), before);
}

TEST_F(WalkEdit, AnEditThatMakesATransitionChangeTwoContactsIsRejected) {
  const auto before = brain_->stances();
  // deleting the single support 3 would go from {R1 L0} to {L2 R1}: release L0 and make L2 at
  // once
  Command del;
  del.kind = CommandKind::DeleteStance;
  del.stance_index = 3;
  Reply r = apply(del);
  EXPECT_EQ(r.code, ReplyCode::Infeasible) << r.message;
  EXPECT_NE(r.message.find("2 contacts"), std::string::npos) << r.message;
  // replacing stance 4 by a stance with both feet moved
  Command up;
  up.kind = CommandKind::UpdateStance;
  up.stance_index = 4;
  up.stance.contacts = {testing::sole("left_sole", 0.4, 0.1),
                        testing::sole("right_sole", 0.3, -0.1)};
  r = apply(up);
  EXPECT_EQ(r.code, ReplyCode::Infeasible) << r.message;
  EXPECT_EQ(brain_->stances(), before);
}

TEST_F(WalkEdit, InsertedStepsAndDeletedTailKeepOneContactPerTransition) {
  using testing::sole;
  const scene::Contact r1 = sole("right_sole", 0.2, -0.1), tap = sole("left_sole", 0.25, 0.1);
  // an extra left-foot tap after stance 2 {R1 L0}: placed at once it would release L0 and make
  // the tap in one transition
  const Reply early = apply(insert(3, {tap, r1}));
  EXPECT_EQ(early.code, ReplyCode::Infeasible) << early.message;
  ASSERT_EQ(stances().size(), 7u);
  // in order: release L0 ({R1}), then make the tap ({tap R1}); the old {R1} releases it again
  ASSERT_TRUE(apply(insert(3, {r1})).accepted());
  ASSERT_TRUE(apply(insert(4, {tap, r1})).accepted());
  ASSERT_EQ(stances().size(), 9u);
  EXPECT_EQ(at(4, "left_sole"), tap.pose.position);
  EXPECT_EQ(stances()[5].label, "w3");
  // the walk ends two stances earlier: delete the last two (each deletion leaves a valid end)
  Command del;
  del.kind = CommandKind::DeleteStance;
  del.stance_index = 8;
  ASSERT_TRUE(apply(del).accepted());
  del.stance_index = 7;
  ASSERT_TRUE(apply(del).accepted());
  ASSERT_EQ(stances().size(), 7u);
  EXPECT_EQ(stances().back().label, "w4");
  for (std::size_t i = 1; i < stances().size(); ++i) EXPECT_EQ(changes(i), 1) << "into " << i;
}

}  // namespace
}  // namespace corniche::core
