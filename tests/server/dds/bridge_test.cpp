// The DDS bridge with a loop on the fake plant, and the client's session, in one process over
// loopback: replies, instance addressing, late joiners, ROS 2 joint states.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <thread>

#include "client/command_spec.hpp"
#include "client/session.hpp"
#include "server/core/loop.hpp"
#include "server/dds/bridge.hpp"
#include "tests/server/core/fake_world.hpp"

namespace corniche {
namespace {

using namespace std::chrono_literals;

// Loopback only, so tests never leave the machine (docs/dependencies.md).
const bool kLoopback = [] {
  setenv("CYCLONEDDS_URI",
         "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
         "</General>",
         1);
  return true;
}();

// A server: loop on the fake world plus its DDS bridge.
struct Server {
  core::Loop loop;
  dds::Bridge bridge;
  Server(const std::string& instance, dds_domainid_t domain, const std::string& scene,
         core::ClockMode clock = core::ClockMode::Stepped)
      : loop(config(clock), core::testing::fake_factory(), scene),
        bridge(options(instance, domain), loop.snapshots(), loop.commands(), loop.events()) {
    loop.start();
  }
  static core::LoopConfig config(core::ClockMode clock) {
    core::LoopConfig c;
    c.clock = clock;
    c.state_rate_hz = 1000.0;
    return c;
  }
  static dds::BridgeOptions options(const std::string& instance, dds_domainid_t domain) {
    dds::BridgeOptions o;
    o.instance = instance;
    o.domain = domain;
    return o;
  }
};

client::ReplyView send(client::Session& s, client::CommandSpec spec) {
  client::CommandSample sample(std::move(spec));
  return s.send(sample.get(), 5s);
}

client::CommandSpec kind(corniche_msg_CommandKind k) {
  client::CommandSpec c;
  c.kind = k;
  return c;
}

TEST(Bridge, CommandsGetTheirReplyAndRejectionsNameTheField) {
  ASSERT_TRUE(kLoopback);
  Server server("solo", 61, "a");
  client::Session s(61, "solo");
  s.connect(10s);

  client::CommandSpec step = kind(corniche_msg_CMD_STEP);
  step.steps = 40;
  const auto r = send(s, step);
  EXPECT_EQ(r.code, "accepted") << r.message;
  EXPECT_EQ(r.step, 0u);
  std::optional<client::StateView> st;
  for (int i = 0; i < 100 && !(st && st->step == 40); ++i) st = s.next_state(100ms);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->step, 40u);
  EXPECT_TRUE(st->paused);

  client::CommandSpec bad = kind(corniche_msg_CMD_MOVE_CONTACT);
  bad.stance_index = 3;
  bad.robot_surface = "left_sole";
  bad.position = {0.3, std::nan(""), 0.0};
  const auto rb = send(s, bad);
  EXPECT_EQ(rb.code, "invalid_value");
  EXPECT_EQ(rb.field, "pose");
  client::CommandSpec unknown = kind(corniche_msg_CMD_PICKUP);
  unknown.object = "unicorn";
  const auto ru = send(s, unknown);
  EXPECT_EQ(ru.code, "unknown_object");
  EXPECT_NE(ru.message.find("unicorn"), std::string::npos);
}

TEST(Bridge, TwoServersOnOneDomainAreAddressedIndependently) {
  Server alpha("alpha", 62, "scene-alpha");
  Server beta("beta", 62, "scene-beta");
  client::Session to_alpha(62, "alpha"), to_beta(62, "beta");
  to_alpha.connect(10s);
  to_beta.connect(10s);

  client::CommandSpec step = kind(corniche_msg_CMD_STEP);
  step.steps = 30;
  ASSERT_TRUE(send(to_alpha, step).accepted());
  std::optional<client::StateView> a;
  for (int i = 0; i < 100 && !(a && a->step == 30); ++i) a = to_alpha.next_state(100ms);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->step, 30u);
  // beta never saw the command
  std::this_thread::sleep_for(100ms);
  auto b = to_beta.state(2s);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->step, 0u);
  // and each session only sees its own server's stance sequence
  EXPECT_EQ(to_alpha.stances(2s)->scene, "scene-alpha");
  EXPECT_EQ(to_beta.stances(2s)->scene, "scene-beta");
}

TEST(Bridge, ALateJoiningClientGetsTheCurrentStanceSequence) {
  Server server("late", 63, "a");
  {
    client::Session early(63, "late");
    early.connect(10s);
    client::CommandSpec move = kind(corniche_msg_CMD_MOVE_CONTACT);
    move.stance_index = 4;
    move.robot_surface = "right_sole";
    move.position = {0.42, -0.15, 0.0};
    const auto r = send(early, move);
    ASSERT_TRUE(r.accepted()) << r.message;
  }
  std::this_thread::sleep_for(200ms);  // the sequence was published before this client existed
  client::Session late(63, "late");
  auto v = late.stances(5s);
  ASSERT_TRUE(v);
  ASSERT_EQ(v->stances.size(), 5u);
  EXPECT_GT(v->revision, 0u);
  const auto& c = v->stances[4].contacts[1];
  EXPECT_EQ(c.robot_surface, "right_sole");
  EXPECT_DOUBLE_EQ(c.position[0], 0.42);
  EXPECT_DOUBLE_EQ(c.position[1], -0.15);
  EXPECT_EQ(v->stances[0].status, "active");
}

TEST(Bridge, JointStatesArePublishedForRos2Tools) {
  Server server("ros", 64, "a", core::ClockMode::Fast);
  proto::Participant pp(64);
  // a plain reader of the ROS 2 topic in the default partition, as ROS 2's rmw creates it
  const dds_entity_t topic = proto::make_topic(pp.get(), proto::Topic::JointStates);
  const dds_entity_t reader = proto::make_reader(pp.get(), topic, proto::Topic::JointStates);
  EXPECT_STREQ(sensor_msgs_msg_dds__JointState__desc.m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  void* samples[1] = {nullptr};
  dds_sample_info_t info;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    samples[0] = nullptr;
    const dds_return_t n = dds_take(reader, samples, &info, 1, 1);
    if (n > 0 && info.valid_data) {
      const auto* js = static_cast<const sensor_msgs_msg_dds__JointState_*>(samples[0]);
      ASSERT_EQ(js->name._length, 3u);
      EXPECT_STREQ(js->name._buffer[0], "j0");
      EXPECT_EQ(js->position._length, 3u);
      EXPECT_EQ(js->effort._length, 3u);
      got = true;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_TRUE(got);
}

}  // namespace
}  // namespace corniche
