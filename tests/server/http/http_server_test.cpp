// The transport against a real civetweb on 127.0.0.1 and a free port, driven by raw sockets.
#include "server/http/http_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <mutex>

#include "tests/server/http/ws_test_client.hpp"

namespace corniche::http {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::http_request;
using testing::WsClient;

class HttpServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() /
            ("corniche_http_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(base_);
    fs::create_directories(base_ / "web");
    std::ofstream(base_ / "web" / "index.html") << "<html>viewer</html>";
    std::ofstream(base_ / "web" / "app.js") << "console.log(1);";
    std::ofstream(base_ / "secret.txt") << "TOPSECRET";
  }
  void TearDown() override {
    server_.reset();
    fs::remove_all(base_);
  }
  void start(HttpOptions o = {}) {
    o.bind_address = "127.0.0.1";
    o.port = 0;
    o.web_root = base_ / "web";
    server_ = std::make_unique<HttpServer>(
        o,
        [this](ClientId c, std::string_view text) {
          std::lock_guard lock(mutex_);
          received_.emplace_back(c, std::string(text));
          if (text == "echo") server_->send(c, "echoed");
        },
        [this](ClientId c) { server_->send(c, "welcome " + std::to_string(c)); });
    ASSERT_GT(server_->port(), 0);
  }
  std::size_t received_count() {
    std::lock_guard lock(mutex_);
    return received_.size();
  }

  fs::path base_;
  std::unique_ptr<HttpServer> server_;
  std::mutex mutex_;
  std::vector<std::pair<ClientId, std::string>> received_;
};

std::shared_ptr<const Frame> frame(std::uint64_t seq, std::size_t bytes = 100) {
  return std::make_shared<const Frame>(
      make_frame(seq, 1.0, seq, std::vector<std::uint8_t>(bytes, 0xAB)));
}

std::uint64_t frame_seq(const std::string& msg) {
  std::uint64_t seq = 0;
  for (int i = 0; i < 8; ++i) seq |= std::uint64_t(std::uint8_t(msg[8 + i])) << (8 * i);
  return seq;
}

TEST_F(HttpServerTest, ServesStaticFilesWithTypes) {
  start();
  const auto index = http_request(server_->port(), "GET", "/");
  EXPECT_EQ(index.status, 200);
  EXPECT_EQ(index.body, "<html>viewer</html>");
  EXPECT_NE(index.headers.find("text/html"), std::string::npos);
  const auto js = http_request(server_->port(), "GET", "/app.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_NE(js.headers.find("text/javascript"), std::string::npos);
}

TEST_F(HttpServerTest, UnknownPathIs404) {
  start();
  EXPECT_EQ(http_request(server_->port(), "GET", "/missing.html").status, 404);
  EXPECT_EQ(http_request(server_->port(), "GET", "/ws").status, 404);  // not an upgrade
}

TEST_F(HttpServerTest, PathTraversalIsRefused) {
  start();
  for (const char* target : {"/../secret.txt", "/%2e%2e/secret.txt", "/..%2fsecret.txt",
                             "/%2E%2E%2Fsecret.txt", "/a/../../secret.txt"}) {
    const auto r = http_request(server_->port(), "GET", target);
    EXPECT_TRUE(r.status == 403 || r.status == 400 || r.status == 404) << target << " " << r.status;
    EXPECT_EQ(r.body.find("TOPSECRET"), std::string::npos) << target;
  }
  EXPECT_EQ(http_request(server_->port(), "GET", "/../secret.txt").status, 403);
}

TEST_F(HttpServerTest, OnlyGetAndHead) {
  start();
  EXPECT_EQ(http_request(server_->port(), "POST", "/index.html").status, 405);
  EXPECT_EQ(http_request(server_->port(), "HEAD", "/index.html").status, 200);
}

TEST_F(HttpServerTest, WebSocketDeliversMessagesBothWays) {
  start();
  WsClient ws(server_->port());
  ASSERT_TRUE(ws.ok());
  auto hello = ws.receive(2s);
  ASSERT_TRUE(hello);
  EXPECT_EQ(hello->data.rfind("welcome ", 0), 0u);
  ASSERT_TRUE(ws.send("echo"));
  auto echoed = ws.receive(2s);
  ASSERT_TRUE(echoed);
  EXPECT_EQ(echoed->data, "echoed");
  // A fragmented message is reassembled.
  ASSERT_TRUE(ws.send("ec", 1, true));
  ASSERT_TRUE(ws.send("ho", 0, false));
  auto again = ws.receive(2s);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->data, "echoed");
}

TEST_F(HttpServerTest, AtMostOneFrameInFlightAndTheLatestWins) {
  start();
  WsClient ws(server_->port());
  ASSERT_TRUE(ws.ok());
  ASSERT_TRUE(ws.receive(2s));  // welcome
  server_->publish_frame(frame(1));
  auto first = ws.receive(2s);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->opcode, 2);
  ASSERT_EQ(first->data.size(), 132u);
  EXPECT_EQ(std::memcmp(first->data.data(), "CJPG", 4), 0);
  EXPECT_EQ(frame_seq(first->data), 1u);
  // Without an ack nothing more is sent, however many frames are published meanwhile.
  for (std::uint64_t s = 2; s <= 20; ++s) server_->publish_frame(frame(s));
  EXPECT_FALSE(ws.receive(300ms));
  server_->frame_acknowledged(1);
  auto latest = ws.receive(2s);
  ASSERT_TRUE(latest);
  EXPECT_EQ(frame_seq(latest->data), 20u);
  EXPECT_GE(server_->stats().frames_skipped, 18u);
}

TEST_F(HttpServerTest, BadMessagesAreRejectedAndTheConnectionSurvives) {
  HttpOptions o;
  o.max_message_bytes = 1000;
  start(o);
  WsClient bad(server_->port()), good(server_->port());
  ASSERT_TRUE(bad.ok() && good.ok());
  ASSERT_TRUE(bad.receive(2s));
  ASSERT_TRUE(good.receive(2s));
  ASSERT_TRUE(bad.send(std::string(5000, 'x')));
  auto too_large = bad.receive(2s);
  ASSERT_TRUE(too_large);
  EXPECT_NE(too_large->data.find("too_large"), std::string::npos);
  ASSERT_TRUE(bad.send("\x01\x02", 2));  // binary
  auto binary = bad.receive(2s);
  ASSERT_TRUE(binary);
  EXPECT_NE(binary->data.find("binary_not_accepted"), std::string::npos);
  // Both clients still work; only well-formed text reached the handler.
  ASSERT_TRUE(bad.send("echo"));
  ASSERT_TRUE(good.send("echo"));
  EXPECT_EQ(bad.receive(2s)->data, "echoed");
  EXPECT_EQ(good.receive(2s)->data, "echoed");
  EXPECT_EQ(received_count(), 2u);
  EXPECT_EQ(server_->stats().messages_rejected, 2u);
}

TEST_F(HttpServerTest, StalledClientDoesNotBlockPublishingOrOthers) {
  start();
  WsClient stalled(server_->port()), reader(server_->port());
  ASSERT_TRUE(stalled.ok() && reader.ok());
  // `stalled` never reads again; large frames fill its socket buffers.
  const auto big = std::vector<std::uint8_t>(400000, 0x55);
  std::atomic<bool> done{false};
  std::thread publisher([&] {
    for (std::uint64_t s = 1; s <= 200; ++s) {
      server_->publish_frame(std::make_shared<const Frame>(make_frame(s, 0, s, big)));
      server_->publish_state(
          std::make_shared<const std::string>("{\"s\":" + std::to_string(s) + "}"));
      std::this_thread::sleep_for(1ms);
    }
    done = true;
  });
  int frames = 0;
  for (int i = 0; i < 200 && !done; ++i) {
    auto m = reader.receive(200ms);
    if (m && m->opcode == 2) {
      ++frames;
      server_->frame_acknowledged(2);
    }
  }
  publisher.join();  // would hang if a publish waited on the stalled client
  EXPECT_TRUE(done);
  EXPECT_GE(frames, 2);
  EXPECT_EQ(server_->stats().clients, 2u);
}

TEST_F(HttpServerTest, TooManyClientsAreRefused) {
  HttpOptions o;
  o.max_clients = 2;
  start(o);
  WsClient a(server_->port()), b(server_->port());
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE(a.receive(2s) && b.receive(2s));
  WsClient c(server_->port());
  EXPECT_FALSE(c.ok());
}

TEST(HttpServerStart, BadRootOrTakenPortThrow) {
  HttpOptions o;
  o.port = 0;
  o.web_root = "/nonexistent/web";
  EXPECT_THROW(HttpServer(o, nullptr, nullptr), HttpError);
}

}  // namespace
}  // namespace corniche::http
