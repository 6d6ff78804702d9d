// The browser viewer's server side: the WebSocket protocol (PROTOCOL.md) on top of HttpServer.
// It streams state at about 30 Hz from the latest snapshot, the plan and the stance sequence
// when they change (and to every late joiner), frames from the render thread, and passes
// browser commands through the same core::CommandQueue (validation and single reply) as DDS.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "server/core/command.hpp"
#include "server/core/event.hpp"
#include "server/core/snapshot.hpp"
#include "server/http/http_server.hpp"

namespace corniche::http {

/// Protocol version in every hello; a client with another major version is refused.
inline constexpr int kProtocolVersion = 1;

/// A camera request from a browser (the camera is shared by all viewers).
struct CameraRequest {
  float d_azimuth = 0.0f, d_elevation = 0.0f;  ///< rad, orbit by
  float zoom = 1.0f;                           ///< distance factor (> 1 moves away)
  std::optional<bool> follow;                  ///< follow the robot's base, or stay put
  bool reset = false;                          ///< back to the default view
};

/// What the viewer serves and where from.
struct ViewerOptions {
  HttpOptions http;
  double state_hz = 30.0;             ///< state message rate, Hz
  std::string instance = "corniche";  ///< server instance name, shown by the page
  std::vector<std::string> scenes;    ///< names offered by the scene selector; when empty,
                                      ///< the *.yaml stems of `scenes_dir`
  std::filesystem::path scenes_dir;   ///< default: <web_root>/../assets/scenes (repo layout)
};

/// Counters for tests and benchmarks.
struct ViewerStats {
  HttpStats http;
  std::uint64_t states_published = 0;
  std::uint64_t commands_submitted = 0;
  std::uint64_t errors_sent = 0;
};

/// The HTTP/WebSocket viewer service. Not copyable; stop it by destroying it.
class ViewerService {
 public:
  /// Starts serving. `snapshots` and `commands` must outlive the service; `events` may be
  /// null; `camera` receives camera requests (may be empty). Throws HttpError.
  ViewerService(ViewerOptions options, const core::SnapshotBuffer& snapshots,
                core::CommandQueue& commands, const core::EventLog* events,
                std::function<void(const CameraRequest&)> camera);
  ~ViewerService();
  ViewerService(const ViewerService&) = delete;
  ViewerService& operator=(const ViewerService&) = delete;

  /// The port listened on.
  int port() const;
  /// Replaces the receiver of camera requests (e.g. a render stream created after the viewer).
  void set_camera_handler(std::function<void(const CameraRequest&)> camera);
  /// Hands a freshly encoded JPEG of simulation step `step` to every client (never blocks).
  void publish_frame(const std::vector<std::uint8_t>& jpeg, std::uint64_t step);
  /// Number of WebSocket clients connected.
  std::size_t clients() const;
  /// Counters so far.
  ViewerStats stats() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace corniche::http
