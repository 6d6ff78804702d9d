// The client's script and command parsing (no DDS): conditions, YAML commands, script errors
// naming file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "client/script.hpp"

namespace corniche::client {
namespace {

StateView state() {
  StateView s;
  s.step = 1200;
  s.active_stance = 3;
  s.done = false;
  s.phase = "support";
  s.base = {0.5, 0.0, 0.8};
  return s;
}

TEST(Condition, TermsAreJoinedWithAnd) {
  const Condition c = parse_condition("step >= 1000 and phase == support and done == false", "t");
  std::string why;
  EXPECT_TRUE(evaluate(c, state(), &why)) << why;
  const Condition d = parse_condition("active_stance > 3", "t");
  EXPECT_FALSE(evaluate(d, state(), &why));
  EXPECT_EQ(why, "active_stance is 3 (wanted > 3)");
  EXPECT_TRUE(evaluate(parse_condition("base_x < 0.51", "t"), state(), nullptr));
}

TEST(Condition, BadFieldsAndOperatorsAreRefused) {
  EXPECT_THROW(parse_condition("speed > 1", "f.yaml:3"), SpecError);
  EXPECT_THROW(parse_condition("step => 1", "f.yaml:3"), SpecError);
  EXPECT_THROW(parse_condition("step > 1 or done == true", "f.yaml:3"), SpecError);
  EXPECT_THROW(parse_condition("step >", "f.yaml:3"), SpecError);
}

TEST(CommandSpec, ReadsYamlIncludingNonFiniteValues) {
  const YAML::Node n = YAML::Load(
      "{kind: move_contact, stance_index: 4, robot_surface: left_foot, position: [.nan, 1, 2], "
      "yaw: 90}");
  const CommandSpec c = command_from_yaml(n, "x");
  EXPECT_EQ(c.kind, corniche_msg_CMD_MOVE_CONTACT);
  EXPECT_EQ(c.stance_index, 4);
  EXPECT_TRUE(std::isnan(c.position[0]));
  EXPECT_NEAR(c.orientation[2], std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c.orientation[3], std::sqrt(0.5), 1e-12);
  CommandSample sample(c);
  EXPECT_STREQ(sample.get().robot_surface, "left_foot");
  EXPECT_TRUE(std::isnan(sample.get().pose.position[0]));
}

TEST(CommandSpec, ErrorsNameTheKey) {
  try {
    command_from_yaml(YAML::Load("{kind: insert_stance, stance: {contacts: [{robot_surface: a, "
                                 "positon: [0, 0, 0]}]}}"),
                      "s.yaml:7: steps[2].command");
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_STREQ(e.what(), "s.yaml:7: steps[2].command.stance.contacts[0].positon: unknown key");
  }
  EXPECT_THROW(command_from_yaml(YAML::Load("{kind: fly}"), "x"), SpecError);
  EXPECT_THROW(command_from_yaml(YAML::Load("{kind: set_clock, clock: slow}"), "x"), SpecError);
}

TEST(Script, LoadsStepsWithTheirLines) {
  const std::string file = ::testing::TempDir() + "/script_test.yaml";
  std::ofstream(file) << "name: demo\n"
                         "steps:\n"
                         "  - command: {kind: step, steps: 10}\n"
                         "  - wait: {event: stance_reached, stance: 2, timeout: 5}\n"
                         "  - command: {kind: pickup, object: box}\n"
                         "    expect: out_of_reach\n"
                         "  - expect: {contact: {robot_surface: left_foot, position: [1, 0, 0]}}\n";
  const Script s = load_script(file);
  ASSERT_EQ(s.steps.size(), 4u);
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.steps[1].kind, ScriptStep::Kind::WaitEvent);
  EXPECT_EQ(*s.steps[1].event_stance, 2);
  EXPECT_EQ(s.steps[1].line, 4);
  EXPECT_EQ(s.steps[2].expect_code, "out_of_reach");
  EXPECT_EQ(s.steps[3].kind, ScriptStep::Kind::ExpectContact);

  std::ofstream(file) << "steps:\n  - wait: {event: levitated}\n";
  try {
    load_script(file);
    FAIL();
  } catch (const SpecError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: steps[0].wait.event: 'levitated'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace corniche::client
