// The render thread: at a configurable rate it asks for the current DrawList (built from the
// latest snapshot, which never makes the simulation wait), renders it offscreen, encodes it as
// JPEG and hands it on. The camera is shared and steered from other threads.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "server/render/camera.hpp"
#include "server/render/draw_list.hpp"
#include "server/render/renderer.hpp"

namespace corniche::render {

/// Size, rate and backend of the rendered stream.
struct RenderLoopOptions {
  Backend backend = Backend::OSMesa;
  int width = 640, height = 480;  ///< pixels
  double fps = 30.0;              ///< upper bound on frames per second
  int jpeg_quality = 80;          ///< 1-100
  Camera camera;                  ///< initial (and reset) view
  bool follow = true;             ///< the camera target follows the robot
};

/// What the fill callback reports about the frame it described.
struct FrameInfo {
  std::uint64_t version = 0;  ///< changes whenever the content changes (e.g. snapshot step)
  std::uint64_t step = 0;     ///< simulation step shown
  Eigen::Vector3f follow_target = Eigen::Vector3f(0, 0, 0.8f);  ///< (3) robot position, m
};

/// Timing figures of the render thread, ms, averaged since start.
struct RenderStats {
  std::uint64_t frames = 0;
  double render_ms = 0.0, encode_ms = 0.0;
};

/// Owns the render thread and its Renderer (created on that thread). Not copyable.
class RenderLoop {
 public:
  /// Fills the list for the next frame (render thread); false means nothing to draw yet.
  using Fill = std::function<bool(DrawList&, FrameInfo&)>;
  /// Receives each encoded frame (render thread); must not block.
  using Sink = std::function<void(const std::vector<std::uint8_t>& jpeg, std::uint64_t step)>;
  /// True while someone watches; frames are not rendered otherwise (may be empty: always).
  using Demand = std::function<bool()>;

  /// Starts the thread; throws RenderError if the backend cannot be created there.
  RenderLoop(RenderLoopOptions options, Fill fill, Sink sink, Demand demand = {});
  /// Stops and joins the thread.
  ~RenderLoop();
  RenderLoop(const RenderLoop&) = delete;
  RenderLoop& operator=(const RenderLoop&) = delete;

  /// Orbits the shared camera about its target, rad.
  void orbit(float d_azimuth, float d_elevation);
  /// Multiplies the camera distance by `factor`.
  void zoom(float factor);
  /// Makes the camera target follow the robot, or stay where it is.
  void set_follow(bool follow);
  /// Returns to the initial view.
  void reset_camera();
  /// The camera as it is now.
  Camera camera() const;
  /// Timing figures so far.
  RenderStats stats() const;
  /// The backend's GL version and renderer string.
  std::string gl_info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corniche::render
