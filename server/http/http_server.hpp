// The HTTP transport: civetweb serving the static files of web/ and a WebSocket at /ws.
// It knows nothing of the simulation: text messages from browsers go to a handler, and the
// owner pushes frames, state and reliable messages. Each client has its own sender thread, so a
// slow client never delays the publisher or the other clients; frames are latest-wins with at
// most one frame in flight per client (the next is sent once the client acknowledged the last).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace corniche::http {

/// Where and how to serve.
struct HttpOptions {
  std::string bind_address = "127.0.0.1";     ///< numeric IPv4 or IPv6 address
  int port = 8080;                            ///< 0 picks a free port (see HttpServer::port)
  std::filesystem::path web_root;             ///< the folder served as "/" (web/)
  std::size_t max_message_bytes = 64 * 1024;  ///< larger WebSocket messages are rejected
  int max_clients = 16;                       ///< more WebSocket connections are refused
  int frame_ack_timeout_ms = 2000;         ///< a frame never acknowledged stops blocking after this
  std::size_t max_queued_messages = 1024;  ///< reliable messages queued per client before it
                                           ///< is disconnected as unresponsive
};

/// A server that cannot start (port taken, bad address, missing web root).
class HttpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// WebSocket client number, unique for the server's lifetime (from 1).
using ClientId = std::uint64_t;

/// One encoded frame as sent to browsers.
struct Frame {
  std::uint64_t seq = 0;    ///< frame number, from 1
  double capture_ms = 0.0;  ///< wall clock (ms since the Unix epoch) when rendering finished
  std::uint64_t step = 0;   ///< simulation step drawn
  std::vector<std::uint8_t> message;  ///< the whole binary message: header then JPEG
};

/// Builds the binary WebSocket message of a frame: a 32-byte little-endian header
/// ("CJPG", u32 header length = 32, u64 seq, f64 capture_ms, u64 step) followed by the JPEG.
Frame make_frame(std::uint64_t seq, double capture_ms, std::uint64_t step,
                 const std::vector<std::uint8_t>& jpeg);

/// Counters for tests and benchmarks.
struct HttpStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_skipped = 0;  ///< replaced by a newer frame before they could be sent
  std::uint64_t messages_received = 0;
  std::uint64_t messages_rejected = 0;  ///< too large, binary, or refused by the transport
  std::size_t clients = 0;
};

/// The civetweb server. Not copyable or movable (its callbacks point at it).
class HttpServer {
 public:
  /// Text message from a client (complete, at most max_message_bytes); runs on that client's
  /// civetweb thread, so it must not block.
  using MessageHandler = std::function<void(ClientId, std::string_view text)>;
  /// A client finished its WebSocket handshake (send it the full current state here).
  using JoinHandler = std::function<void(ClientId)>;

  /// Starts serving; throws HttpError with civetweb's reason if it cannot.
  HttpServer(HttpOptions options, MessageHandler on_message, JoinHandler on_join);
  /// Closes every connection and stops the server.
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// The port actually listened on.
  int port() const;
  /// Offers a frame to every client; each gets it when its previous frame is acknowledged
  /// (a frame still waiting is replaced). Never blocks on a client.
  void publish_frame(std::shared_ptr<const Frame> frame);
  /// Offers a state message to every client, latest-wins like frames but without the ack.
  void publish_state(std::shared_ptr<const std::string> json);
  /// Queues a text message for every client, delivered in order.
  void broadcast(const std::string& json);
  /// Queues a text message for one client; false if it is gone.
  bool send(ClientId client, std::string json);
  /// The client displayed its last frame: it may be sent the next one.
  void frame_acknowledged(ClientId client);
  /// Counters so far.
  HttpStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corniche::http
