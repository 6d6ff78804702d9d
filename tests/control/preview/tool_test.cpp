// corniche-preview end to end: a two-step scene gives a JSON plan whose stance times follow the
// sequence, whose CoM ends at the last stance and whose forces carry the robot; CSV has one row
// per output time; a bad scene path exits with status 2 and names the file.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

std::string run(const std::string& args, int* status) {
  const std::string cmd = std::string(CORNICHE_PREVIEW_TOOL) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int rc = pipe ? pclose(pipe) : -1;
  *status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

const std::string kScene =
    std::string(CORNICHE_SOURCE_DIR) + "/tests/control/preview/data/two_steps.yaml";

TEST(PreviewTool, JsonPlanOfATwoStepScene) {
  int status = 0;
  const std::string out = run("--scene " + kScene + " --json --dt 0.1", &status);
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j["stance_times"].size(), 5u);
  EXPECT_EQ(j["transitions"][0]["kind"], "move_release");
  EXPECT_EQ(j["transitions"][1]["kind"], "move_make");
  const auto& plan = j["plan"];
  ASSERT_GT(plan.size(), 10u);
  const double mass = j["mass"];
  for (const auto& p : plan) {
    double fz = 0.0;
    for (const auto& w : p["wrenches"]) fz += w["force"][2].get<double>();
    // The vertical force sum is m (a3 + g): within a few percent of the weight on flat ground.
    EXPECT_NEAR(fz, mass * 9.81, 0.05 * mass * 9.81) << "t = " << p["t"];
  }
  // The CoM ends between the feet of the last stance (x = 0.2).
  EXPECT_NEAR(plan.back()["com"][0].get<double>(), 0.2, 0.03);
  EXPECT_EQ(j["replans"]["failures"].size(), 0u);
}

TEST(PreviewTool, CsvHasOneRowPerOutputTime) {
  int status = 0;
  const std::string out = run("--scene " + kScene + " --csv --dt 0.5 --after 0.5", &status);
  ASSERT_EQ(status, 0) << out;
  int lines = 0;
  for (char c : out) lines += c == '\n';
  EXPECT_EQ(out.rfind("t,mass,com_x", 0), 0u) << out.substr(0, 80);
  EXPECT_GE(lines, 4);  // header + t = 0, 0.5, 1.0, 1.5
}

TEST(PreviewTool, MissingSceneNamesTheFile) {
  int status = 0;
  const std::string out = run("--scene /nonexistent/scene.yaml", &status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(out.find("/nonexistent/scene.yaml"), std::string::npos) << out;
}

}  // namespace
