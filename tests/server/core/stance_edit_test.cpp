// State-dependent checks of stance edits, pickups and releases through the hold brain.
#include <gtest/gtest.h>

#include "server/core/hold_brain.hpp"
#include "server/core/stance_edit.hpp"
#include "tests/server/core/fake_world.hpp"

namespace corniche::core {
namespace {

class StanceEdit : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = testing::make_scene();
    plant_ = std::make_unique<testing::FakePlant>(*scene_);
    brain_ = std::make_unique<HoldBrain>(scene_, plant_->layout().surface_names);
    plant_->measure(state_);
    brain_->reset(state_);
  }
  Reply apply(const Command& c) { return brain_->apply(c, 42, state_); }
  Command move(int index, const std::string& surface, Eigen::Vector3d p) {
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

}  // namespace
}  // namespace corniche::core
