// Field validation, JSON round trip and the queue's exactly-one-reply rule.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "server/core/command.hpp"
#include "server/core/command_json.hpp"
#include "tests/server/core/fake_world.hpp"

namespace corniche::core {
namespace {

Command update_with(const scene::Stance& s) {
  Command c;
  c.kind = CommandKind::UpdateStance;
  c.stance_index = 2;
  c.stance = s;
  return c;
}

TEST(ValidateFields, NanInAContactPoseIsRejectedNamingTheField) {
  scene::Stance s = testing::make_scene()->stances[2];
  s.contacts[1].pose.position.y() = std::numeric_limits<double>::quiet_NaN();
  auto r = validate_fields(update_with(s));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, ReplyCode::InvalidValue);
  EXPECT_EQ(r->field, "stance.contacts[1].pose");
  EXPECT_NE(r->message.find("stance.contacts[1].pose"), std::string::npos);
}

TEST(ValidateFields, BadNumbersAndMissingFields) {
  Command c;
  c.kind = CommandKind::SetTiming;
  c.stance_index = 1;
  c.duration = std::numeric_limits<double>::infinity();
  EXPECT_EQ(validate_fields(c)->field, "duration");
  c.duration = -1.0;
  EXPECT_EQ(validate_fields(c)->code, ReplyCode::InvalidValue);
  c.duration = 0.5;
  EXPECT_FALSE(validate_fields(c));
  c.stance_index = -1;  // neither index nor label
  EXPECT_EQ(validate_fields(c)->code, ReplyCode::InvalidArgument);

  Command m;
  m.kind = CommandKind::MoveContact;
  m.stance_label = "s3";
  m.robot_surface = "left_sole";
  m.pose.orientation = Eigen::Quaterniond(2.0, 0.0, 0.0, 0.0);  // not unit
  EXPECT_EQ(validate_fields(m)->field, "pose");

  Command st;
  st.kind = CommandKind::Step;
  EXPECT_EQ(validate_fields(st)->field, "steps");
  st.steps = 3;
  EXPECT_FALSE(validate_fields(st));
}

TEST(CommandJson, RoundTripIsExact) {
  Command c;
  c.id = 0xfedcba9876543210ull;
  c.client = "me";
  c.kind = CommandKind::InsertStance;
  c.stance_index = 3;
  c.stance = testing::make_scene()->stances[1];
  c.stance.contacts[0].pose.position.x() = 0.1 + 0.2;  // not representable in short decimal
  c.stance.contacts[0].friction = 0.35;
  c.stance.duration = 1.0 / 3.0;
  c.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Command d = command_from_json(nlohmann::json::parse(to_json(c).dump()));
  EXPECT_EQ(d.id, c.id);
  EXPECT_EQ(d.kind, c.kind);
  EXPECT_EQ(d.stance.contacts[0].pose.position.x(), c.stance.contacts[0].pose.position.x());
  EXPECT_EQ(*d.stance.duration, *c.stance.duration);
  EXPECT_EQ(*d.stance.contacts[0].friction, 0.35);
  EXPECT_EQ(d.pose.orientation.coeffs(), c.pose.orientation.coeffs());
  EXPECT_THROW(command_from_json(nlohmann::json{{"kind", "fly"}}), CommandJsonError);
}

TEST(CommandJson, AnUnreadableFieldIsNamedWhereverItIs) {
  // the field a reply names (the browser path takes it from here), for nested and top fields
  const std::pair<const char*, const char*> cases[] = {
      {R"({"kind": "fly"})", "kind"},
      {R"({"kind": "pause", "id": "seven"})", "id"},
      {R"({"kind": "move_contact", "pose": {"position": [0, 1]}})", "pose.position"},
      {R"({"kind": "insert_stance", "stance": {"contacts": [{}, {"position": [0, 0, "z"]}]}})",
       "stance.contacts[1].position"},
      {R"({"kind": "set_clock", "clock": "warp"})", "clock"},
  };
  for (const auto& [text, field] : cases) {
    try {
      command_from_json(nlohmann::json::parse(text));
      ADD_FAILURE() << text << " was read";
    } catch (const CommandJsonError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(std::string(field) + ": ", 0), 0u) << e.what();
    }
  }
}

TEST(CommandQueue, EveryCommandGetsExactlyOneReply) {
  CommandQueue q(2);
  int replies = 0;
  Command ok;
  ok.kind = CommandKind::Pause;
  Command bad;
  bad.kind = CommandKind::Step;  // steps = 0: rejected at once
  q.submit(ok, [&](const Reply& r) {
    EXPECT_TRUE(r.accepted());
    ++replies;
  });
  q.submit(bad, [&](const Reply& r) {
    EXPECT_EQ(r.code, ReplyCode::InvalidArgument);
    ++replies;
  });
  EXPECT_EQ(replies, 1);
  q.submit(ok, [&](const Reply&) { ++replies; });
  q.submit(ok, [&](const Reply& r) {
    EXPECT_EQ(r.code, ReplyCode::QueueFull);
    ++replies;
  });
  EXPECT_EQ(replies, 2);
  std::vector<PendingCommand> p;
  ASSERT_EQ(q.drain(p), 2u);
  p[0].reply(accept(p[0].command, 7));
  q.submit(ok, [&](const Reply&) { ++replies; });
  q.close();  // the queued one is answered ShuttingDown
  EXPECT_EQ(replies, 4);
  auto f = q.submit(ok);
  EXPECT_EQ(f.get().code, ReplyCode::ShuttingDown);
}

}  // namespace
}  // namespace corniche::core
