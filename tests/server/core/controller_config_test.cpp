// The server's controller configuration layers (server/core/controller_config.hpp): defaults <
// robot description's controller: section < --controller file < --wbc-period, each layer named;
// the report and the journal carry the configuration.
#include "server/core/controller_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "control/wholebody/config_file.hpp"
#include "server/core/journal.hpp"
#include "server/core/report.hpp"

namespace cc = corniche::core;
namespace cw = corniche::wholebody;
namespace fs = std::filesystem;

namespace {

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("corniche_controller_config_test_" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(ServerControllerConfig, LayersApplyInOrderOfPrecedence) {
  // the robot sets com_z and the period, the file the posture weight and the period, the flag
  // the period: each key ends at the highest layer that sets it
  const fs::path robot = write_file("robot.yaml",
                                    "name: r\nurdf: r.urdf\ncontroller:\n  wbc_period_steps: 2\n"
                                    "  weights: {com_z: 30, posture: 0.5}\n");
  const fs::path file = write_file("file.yaml", "wbc_period_steps: 3\nweights: {posture: 1.5}\n");
  cc::ControllerSources s;
  s.file = file;
  s.wbc_period_steps = 4;
  const cc::ResolvedController all = cc::resolve_controller_config(s, robot);
  EXPECT_EQ(all.config.weights.com_z, 30.0);
  EXPECT_EQ(all.config.weights.posture, 1.5);
  EXPECT_EQ(all.config.wbc_period_steps, 4);
  EXPECT_EQ(all.config.weights.com_xy, cw::ControllerConfig{}.weights.com_xy);
  ASSERT_EQ(all.layers.size(), 4u);
  EXPECT_EQ(all.layers[0], "defaults");
  EXPECT_EQ(all.layers[1], "robot " + robot.string());
  EXPECT_EQ(all.layers[2], "file " + file.string());
  EXPECT_EQ(all.layers[3], "--wbc-period 4");

  s.wbc_period_steps.reset();
  EXPECT_EQ(cc::resolve_controller_config(s, robot).config.wbc_period_steps, 3);
  s.file.clear();
  const cc::ResolvedController robot_only = cc::resolve_controller_config(s, robot);
  EXPECT_EQ(robot_only.config.wbc_period_steps, 2);
  EXPECT_EQ(robot_only.config.weights.posture, 0.5);
  // a robot description without the section adds no layer
  const fs::path plain = write_file("plain.yaml", "name: r\nurdf: r.urdf\n");
  const cc::ResolvedController none = cc::resolve_controller_config(s, plain);
  EXPECT_EQ(none.layers, std::vector<std::string>{"defaults"});
  EXPECT_EQ(none.config.wbc_period_steps, cw::ControllerConfig{}.wbc_period_steps);
}

TEST(ServerControllerConfig, ErrorsNameTheLayer) {
  const fs::path robot = write_file("bad_robot.yaml", "controller:\n  gains: {com_kd: -2}\n");
  try {
    cc::resolve_controller_config({}, robot);
    FAIL() << "accepted";
  } catch (const cw::ConfigError& e) {
    EXPECT_EQ(e.file(), robot.string());
    EXPECT_EQ(e.key(), "controller.gains.com_kd");
  }
  // a flag that breaks a relation the file's values set up names the flag
  const fs::path file =
      write_file("short_preview.yaml", "wbc_period_steps: 1\npreview_period_steps: 4\n");
  cc::ControllerSources s;
  s.file = file;
  s.wbc_period_steps = 5;
  try {
    cc::resolve_controller_config(s, "");
    FAIL() << "accepted";
  } catch (const cw::ConfigError& e) {
    EXPECT_EQ(e.file(), "--wbc-period");
    EXPECT_EQ(e.key(), "wbc_period_steps");
  }
}

TEST(ServerControllerConfig, TorqueModeOverridesTheRateAndTheJointState) {
  const fs::path file = write_file("period4.yaml", "wbc_period_steps: 4\n");
  cc::ControllerSources s;
  s.file = file;
  s.torque_mode = true;
  const cc::ResolvedController r = cc::resolve_controller_config(s, "");
  EXPECT_EQ(r.config.wbc_period_steps, 1);
  EXPECT_FALSE(r.config.internal_joint_state);
  EXPECT_EQ(r.layers.back(), "--joint-mode torque");
  ASSERT_EQ(r.overridden.size(), 2u);
  EXPECT_EQ(r.overridden[0], "wbc_period_steps: 4 -> 1");
}

TEST(ServerControllerConfig, JournalTextReplacesTheLowerLayers) {
  cw::ControllerConfig recorded;
  recorded.wbc_period_steps = 5;
  recorded.eliminate_torques = true;
  recorded.weights.posture = 0.7;
  const fs::path robot = write_file("robot2.yaml", "controller:\n  weights: {posture: 3}\n");
  cc::ControllerSources s;
  s.journal_text = cw::write_controller_config(recorded);
  const cc::ResolvedController r = cc::resolve_controller_config(s, robot);
  EXPECT_EQ(r.config.weights.posture, 0.7);
  EXPECT_EQ(r.config.wbc_period_steps, 5);
  EXPECT_TRUE(r.config.eliminate_torques);
  EXPECT_EQ(r.layers.back(), "journal");

  // the journal header keeps the text through a write and a read
  const fs::path j = fs::temp_directory_path() / "corniche_controller_config_test.journal";
  {
    cc::JournalWriter w(j, cc::JournalHeader{"robot.yaml", "scene.yaml", 0.001, s.journal_text});
    w.finish(10, "0123456789abcdef");
  }
  EXPECT_EQ(cc::read_journal(j).header.controller, s.journal_text);
}

// --joint-mode is part of what a replay must match: written, read back, "pd" when a journal of an
// older server has none, and an unknown value is an error naming the line and the key.
TEST(ServerControllerConfig, JournalHeaderKeepsTheJointMode) {
  const fs::path j = fs::temp_directory_path() / "corniche_joint_mode_test.journal";
  cc::JournalHeader h{"robot.yaml", "scene.yaml", 0.001, ""};
  h.joint_mode = "torque";
  {
    cc::JournalWriter w(j, h);
    w.finish(3, "0123456789abcdef");
  }
  EXPECT_EQ(cc::read_journal(j).header.joint_mode, "torque");

  const auto write_header = [&](const std::string& line) {
    std::ofstream(j, std::ios::trunc) << line << "\n{\"end_tick\": 3, \"state_hash\": \"00\"}\n";
  };
  write_header(R"({"corniche_journal": 1, "robot": "r", "scene": "s", "dt": 0.001})");
  EXPECT_EQ(cc::read_journal(j).header.joint_mode, "pd");
  write_header(R"({"corniche_journal": 1, "scene": "s", "joint_mode": "velocity"})");
  try {
    cc::read_journal(j);
    ADD_FAILURE() << "joint_mode 'velocity' was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":1: joint_mode: 'velocity' is neither pd nor torque"),
              std::string::npos)
        << e.what();
  }
}

TEST(ServerControllerConfig, ReportCarriesTheConfiguration) {
  cw::ControllerConfig c;
  c.wbc_period_steps = 5;
  c.weights.com_z = 25.0;
  c.gains.momentum_from_plan = false;
  c.machine.max_qp_failures = 9;
  const nlohmann::json j = cc::controller_json(c);
  EXPECT_EQ(j.at("wbc_period_steps").get<int>(), 5);
  EXPECT_EQ(j.at("weights").at("com_z").get<double>(), 25.0);
  EXPECT_FALSE(j.at("gains").at("momentum_from_plan").get<bool>());
  EXPECT_EQ(j.at("machine").at("max_qp_failures").get<int>(), 9);
  std::size_t keys = 0;
  for (const auto& [k, v] : j.items()) keys += v.is_object() ? v.size() : 1;
  EXPECT_EQ(keys, cw::controller_config_fields().size());

  cc::RunResult r;
  r.ticks = 1000;
  r.timings.wbc_cycles = 200;
  r.timings.preview_replans = 10;
  const nlohmann::json rep = cc::report_json(r, {{"controller", j}});
  EXPECT_EQ(rep.at("wbc_cycles").get<std::size_t>(), 200u);
  EXPECT_EQ(rep.at("preview_replans").get<std::size_t>(), 10u);
  EXPECT_EQ(rep.at("controller").at("wbc_period_steps").get<int>(), 5);
  EXPECT_TRUE(rep.contains("completed"));
  EXPECT_FALSE(cc::report_json(r).contains("controller"));
}
