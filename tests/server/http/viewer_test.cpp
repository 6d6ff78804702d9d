// The viewer protocol end to end: hello, late-joiner replay, state/plan streaming, commands
// through the real core::CommandQueue (field validation and one reply each), error replies.
#include "server/http/viewer.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/server/http/synthetic_sim.hpp"
#include "tests/server/http/ws_test_client.hpp"

namespace corniche::http {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using testing::WsClient;

class ViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / "corniche_viewer_test_web";
    fs::create_directories(root_);
    std::ofstream(root_ / "index.html") << "x";
    sim_ = std::make_unique<testing::SyntheticSim>(buffer_, queue_, &events_);
    ViewerOptions o;
    o.http.port = 0;
    o.http.web_root = root_;
    o.http.max_message_bytes = 4096;
    o.scenes = {"flat", "carry"};
    viewer_ = std::make_unique<ViewerService>(o, buffer_, queue_, &events_,
                                              [this](const CameraRequest& r) {
                                                std::lock_guard lock(camera_mutex_);
                                                camera_.push_back(r);
                                              });
  }
  void TearDown() override {
    viewer_.reset();
    sim_.reset();
  }

  // The next text message of the given type (skipping others), or null json.
  static json next(WsClient& ws, const std::string& type, std::chrono::milliseconds t = 3s) {
    const auto deadline = std::chrono::steady_clock::now() + t;
    while (std::chrono::steady_clock::now() < deadline) {
      auto m = ws.receive(std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now()));
      if (!m) break;
      if (m->opcode != 1) continue;
      json j = json::parse(m->data, nullptr, false);
      if (j.is_object() && j.value("type", "") == type) return j;
    }
    return json();
  }

  fs::path root_;
  core::SnapshotBuffer buffer_;
  core::CommandQueue queue_;
  core::EventLog events_;
  std::unique_ptr<testing::SyntheticSim> sim_;
  std::unique_ptr<ViewerService> viewer_;
  std::mutex camera_mutex_;
  std::vector<CameraRequest> camera_;
};

TEST_F(ViewerTest, LateJoinerGetsHelloThenTheFullState) {
  std::this_thread::sleep_for(100ms);  // the ticker has cached stances, plan, state
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  auto first = ws.receive(2s);
  ASSERT_TRUE(first);
  const json hello = json::parse(first->data);
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["protocol"], kProtocolVersion);
  EXPECT_EQ(hello["scenes"], json({"flat", "carry"}));
  const json stances = next(ws, "stances");
  ASSERT_TRUE(stances.is_object());
  EXPECT_EQ(stances["stances"].size(), 3u);
  EXPECT_EQ(stances["stances"][0]["status"], "active");
  const json plan = next(ws, "plan");
  ASSERT_TRUE(plan.is_object());
  EXPECT_EQ(plan["t"].size(), 21u);
  EXPECT_EQ(plan["com"].size(), 21u);
}

TEST_F(ViewerTest, StateStreamsWithDerivedPlotValues) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  json a = next(ws, "state"), b = next(ws, "state"), c = next(ws, "state");
  ASSERT_TRUE(c.is_object());
  EXPECT_GT(c["step"].get<std::uint64_t>(), a["step"].get<std::uint64_t>());
  // Normal forces of the two feet carry the synthetic weight (60 kg).
  double total = 0;
  for (const auto& ct : c["contacts"]) total += ct["normal_force"].get<double>();
  EXPECT_NEAR(total, 60 * 9.81, 1e-6);
  // L̇z of the preview: synthetic plan L_z = 0.45 sin(2t) -> derivative 0.9 cos(2t), sampled
  // every 0.1 s, so the secant slope is within 0.9 * (1 - cos(0.1)) + 0.9*0.1 of it.
  const double t = c["sim_time"].get<double>();
  ASSERT_TRUE(c["ldot_z"]["preview"].is_number());
  EXPECT_NEAR(c["ldot_z"]["preview"].get<double>(), 0.9 * std::cos(2 * t), 0.1);
  // Planned CoM interpolated at t: y = 0.95 * 0.05 sin(2t).
  ASSERT_TRUE(c["com_plan"].is_array());
  EXPECT_NEAR(c["com_plan"][1].get<double>(), 0.95 * 0.05 * std::sin(2 * t), 2e-3);
  EXPECT_TRUE(c["ldot_z"]["wholebody"].is_number());
}

TEST_F(ViewerTest, CommandsGetExactlyOneReplyThroughTheCommandQueue) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  ws.send(R"({"type":"command","id":7,"kind":"pickup","object":"box"})");
  json r = next(ws, "reply");
  ASSERT_TRUE(r.is_object());
  EXPECT_EQ(r["id"], 7);
  EXPECT_EQ(r["accepted"], true);
  ws.send(R"({"type":"command","id":8,"kind":"pickup","object":"box"})");
  r = next(ws, "reply");
  EXPECT_EQ(r["id"], 8);
  EXPECT_EQ(r["accepted"], false);
  EXPECT_EQ(r["code"], "wrong_state");
  // A field of the wrong type is rejected at the boundary, naming the field.
  ws.send(R"({"type":"command","id":9,"kind":"step","steps":"many"})");
  r = next(ws, "reply");
  EXPECT_EQ(r["id"], 9);
  EXPECT_EQ(r["accepted"], false);
  EXPECT_EQ(r["code"], "invalid_argument");
  EXPECT_EQ(r["field"], "steps");
  // A value that core::validate_fields refuses (the same check DDS commands go through).
  ws.send(R"({"type":"command","id":10,"kind":"set_timing","stance_index":1,"duration":-2})");
  r = next(ws, "reply");
  EXPECT_EQ(r["id"], 10);
  EXPECT_EQ(r["accepted"], false);
  EXPECT_EQ(r["code"], "invalid_value");
  ws.send(R"({"type":"command","id":11,"kind":"teleport"})");
  r = next(ws, "reply");
  EXPECT_EQ(r["id"], 11);
  EXPECT_EQ(r["field"], "kind");
}

TEST_F(ViewerTest, PauseStopsTheStepCounter) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  ws.send(R"({"type":"command","id":1,"kind":"pause"})");
  ASSERT_EQ(next(ws, "reply")["accepted"], true);
  std::this_thread::sleep_for(100ms);
  const auto s1 = next(ws, "state")["step"].get<std::uint64_t>();
  std::this_thread::sleep_for(100ms);
  const json later = next(ws, "state");
  EXPECT_EQ(later["step"].get<std::uint64_t>(), s1);
  EXPECT_EQ(later["paused"], true);
}

TEST_F(ViewerTest, EveryInvalidMessageGetsAnErrorReply) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  const std::pair<const char*, const char*> cases[] = {
      {"not json", "bad_json"},
      {"[1,2]", "not_object"},
      {R"({"kind":"pause"})", "missing_type"},
      {R"({"type":"dance"})", "unknown_type"},
      {R"({"type":"hello","protocol":99})", "unsupported_protocol"},
      {R"({"type":"camera","zoom":-1})", "bad_field"},
      {R"({"type":"camera","orbit":[1]})", "bad_field"},
  };
  for (const auto& [msg, code] : cases) {
    ws.send(msg);
    const json e = next(ws, "error");
    ASSERT_TRUE(e.is_object()) << msg;
    EXPECT_EQ(e["code"], code) << msg;
  }
  ws.send(std::string(5000, ' '));
  EXPECT_EQ(next(ws, "error")["code"], "too_large");
  // Still connected and served.
  ws.send(R"({"type":"ping","t":5})");
  EXPECT_EQ(next(ws, "pong")["t"], 5);
}

TEST_F(ViewerTest, CameraRequestsReachTheRenderer) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  ws.send(R"({"type":"camera","orbit":[0.1,-0.2],"zoom":1.5,"follow":false})");
  ws.send(R"({"type":"ping"})");
  ASSERT_TRUE(next(ws, "pong").is_object());  // messages of one client are handled in order
  std::lock_guard lock(camera_mutex_);
  ASSERT_EQ(camera_.size(), 1u);
  EXPECT_FLOAT_EQ(camera_[0].d_azimuth, 0.1f);
  EXPECT_FLOAT_EQ(camera_[0].d_elevation, -0.2f);
  EXPECT_FLOAT_EQ(camera_[0].zoom, 1.5f);
  EXPECT_EQ(camera_[0].follow, false);
}

TEST_F(ViewerTest, FramesCarryTheirHeader) {
  WsClient ws(viewer_->port());
  ASSERT_TRUE(ws.ok());
  ASSERT_TRUE(next(ws, "hello").is_object());
  viewer_->publish_frame({0xFF, 0xD8, 0xFF, 0xD9}, 42);
  for (int i = 0; i < 50; ++i) {
    auto m = ws.receive(2s);
    ASSERT_TRUE(m);
    if (m->opcode != 2) continue;
    ASSERT_EQ(m->data.size(), 36u);
    EXPECT_EQ(m->data.substr(0, 4), "CJPG");
    EXPECT_EQ(std::uint8_t(m->data[24]), 42);  // step, little-endian
    EXPECT_EQ(std::uint8_t(m->data[32]), 0xFF);
    return;
  }
  FAIL() << "no frame";
}

}  // namespace
}  // namespace corniche::http
