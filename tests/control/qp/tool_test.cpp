// The corniche-qp tool: one line per file, and with --json exactly one JSON object per line.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

namespace {

struct ToolRun {
  int exit_code;
  std::vector<std::string> lines;
};

ToolRun run(const std::string& args) {
  const std::string cmd = std::string(CORNICHE_QP_TOOL) + " " + args + " 2>/dev/null";
  FILE* f = popen(cmd.c_str(), "r");
  ToolRun r{-1, {}};
  if (!f) return r;
  char buf[4096];
  while (fgets(buf, sizeof buf, f)) r.lines.emplace_back(buf);
  const int status = pclose(f);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kData = CORNICHE_SOURCE_DIR "/tests/control/qp/data/";

TEST(Tool, JsonLinePerFile) {
  const ToolRun r = run("--json " + kData + "qptest.qps " + kData + "hs21.qps");
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_EQ(r.lines.size(), 2u);
  for (const std::string& l : r.lines) {
    EXPECT_EQ(l.front(), '{');
    EXPECT_EQ(l.substr(l.size() - 2), "}\n");
    for (const char* key : {"\"file\":", "\"status\":\"optimal\"",
                            "\"objective\":", "\"iterations\":", "\"solve_ms\":"})
      EXPECT_NE(l.find(key), std::string::npos) << key << " in " << l;
  }
  EXPECT_NE(r.lines[0].find("\"objective\":4.37187"), std::string::npos) << r.lines[0];
  EXPECT_NE(r.lines[1].find("\"objective\":-99.9599"), std::string::npos) << r.lines[1];
}

TEST(Tool, PlainLineAndErrors) {
  ToolRun r = run(kData + "lp_vertex.qps");
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_NE(r.lines[0].find("optimal"), std::string::npos);
  EXPECT_NE(r.lines[0].find("objective -5"), std::string::npos) << r.lines[0];
  r = run("--json " + kData + "missing.qps");
  EXPECT_EQ(r.exit_code, 1);
  ASSERT_EQ(r.lines.size(), 1u);
  EXPECT_NE(r.lines[0].find("\"status\":\"invalid_input\""), std::string::npos);
  EXPECT_EQ(run("").exit_code, 2);
}

}  // namespace
