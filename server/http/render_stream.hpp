// Frames for the viewer: a render thread that draws the latest snapshot (robot, terrain,
// object, footprints, contact forces, planned CoM) and hands JPEGs to a ViewerService, with
// the browsers' camera requests applied to the shared camera. Wiring in a server's main:
//   auto frames = http::try_start_render_stream(loop.snapshots(), *viewer);
#pragma once

#include <memory>
#include <string>

#include "server/core/snapshot.hpp"
#include "server/http/viewer.hpp"
#include "server/render/render_loop.hpp"

namespace corniche::http {

/// Backend, size, rate and quality of the stream.
struct RenderStreamOptions {
  render::RenderLoopOptions render;  ///< backend (default OSMesa), 640x480, 30 fps, quality 80
  /// Reads CORNICHE_RENDER_BACKEND (osmesa|egl), CORNICHE_RENDER_SIZE (WxH),
  /// CORNICHE_RENDER_FPS and CORNICHE_JPEG_QUALITY over the defaults; throws
  /// std::invalid_argument naming the variable on a bad value.
  static RenderStreamOptions from_env();

  // Setters from text (a flag or a variable), each validating its value: they throw
  // std::invalid_argument "<source>=<value>: <what is expected>" (source names the flag or
  // variable, e.g. "--render-size").
  void set_backend(const std::string& value, const std::string& source);  ///< osmesa | egl
  void set_size(const std::string& value, const std::string& source);     ///< WxH in [16, 4096]
  void set_fps(const std::string& value, const std::string& source);      ///< 1..120 frames/s
  void set_jpeg_quality(const std::string& value, const std::string& source);  ///< 1..100
};

/// Owns the render thread; frames are rendered only while a browser is connected.
class RenderStream {
 public:
  /// Starts rendering for `viewer` (both must outlive the stream) and takes over its camera
  /// requests; throws render::RenderError if the backend cannot start.
  RenderStream(RenderStreamOptions options, const core::SnapshotBuffer& snapshots,
               ViewerService& viewer);
  ~RenderStream();
  RenderStream(const RenderStream&) = delete;
  RenderStream& operator=(const RenderStream&) = delete;

  /// Render and encode timings so far.
  render::RenderStats stats() const;
  /// GL version and renderer of the backend in use.
  std::string gl_info() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Starts a stream with `options`; on failure (backend unavailable) prints the reason to
/// stderr and returns null, so the viewer runs without frames.
std::unique_ptr<RenderStream> try_start_render_stream(const core::SnapshotBuffer& snapshots,
                                                      ViewerService& viewer,
                                                      const RenderStreamOptions& options);
/// Same with RenderStreamOptions::from_env() (a bad variable is printed, and no frames).
std::unique_ptr<RenderStream> try_start_render_stream(const core::SnapshotBuffer& snapshots,
                                                      ViewerService& viewer);

}  // namespace corniche::http
