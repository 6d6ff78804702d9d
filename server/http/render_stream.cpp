#include "server/http/render_stream.hpp"

#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

#include "server/render/scene_drawer.hpp"

namespace corniche::http {
namespace {

int parse_int(const std::string& value, const std::string& source, int lo, int hi) {
  char* end = nullptr;
  const long x = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || x < lo || x > hi)
    throw std::invalid_argument(source + "=" + value + ": expected an integer in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(x);
}

}  // namespace

void RenderStreamOptions::set_backend(const std::string& value, const std::string& source) {
  const auto backend = render::parse_backend(value);
  if (!backend) throw std::invalid_argument(source + "=" + value + ": expected osmesa or egl");
  render.backend = *backend;
}

void RenderStreamOptions::set_size(const std::string& value, const std::string& source) {
  int w = 0, h = 0;
  char extra = 0;
  if (std::sscanf(value.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w < 16 || h < 16 || w > 4096 ||
      h > 4096)
    throw std::invalid_argument(source + "=" + value + ": expected WxH within [16, 4096]");
  render.width = w;
  render.height = h;
}

void RenderStreamOptions::set_fps(const std::string& value, const std::string& source) {
  render.fps = parse_int(value, source, 1, 120);
}

void RenderStreamOptions::set_jpeg_quality(const std::string& value, const std::string& source) {
  render.jpeg_quality = parse_int(value, source, 1, 100);
}

RenderStreamOptions RenderStreamOptions::from_env() {
  RenderStreamOptions o;
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v != nullptr ? v : "";
  };
  if (auto v = env("CORNICHE_RENDER_BACKEND"); !v.empty())
    o.set_backend(v, "CORNICHE_RENDER_BACKEND");
  if (auto v = env("CORNICHE_RENDER_SIZE"); !v.empty()) o.set_size(v, "CORNICHE_RENDER_SIZE");
  if (auto v = env("CORNICHE_RENDER_FPS"); !v.empty()) o.set_fps(v, "CORNICHE_RENDER_FPS");
  if (auto v = env("CORNICHE_JPEG_QUALITY"); !v.empty())
    o.set_jpeg_quality(v, "CORNICHE_JPEG_QUALITY");
  return o;
}

struct RenderStream::Impl {
  const core::SnapshotBuffer& snapshots;
  ViewerService& viewer;
  // Render-thread state: the adapter for the robot of the current layout.
  std::unique_ptr<render::SceneDrawer> drawer;
  std::filesystem::path drawer_robot;
  std::unique_ptr<render::RenderLoop> loop;

  Impl(const core::SnapshotBuffer& s, ViewerService& v) : snapshots(s), viewer(v) {}

  bool fill(render::DrawList& list, render::FrameInfo& info) {
    const auto snap = snapshots.latest();
    if (!snap) return false;
    const std::filesystem::path robot =
        snap->layout ? snap->layout->robot_description : std::filesystem::path();
    if (!drawer || robot != drawer_robot) {
      // Load the robot (and its meshes) here, on the render thread: the simulation never waits.
      std::shared_ptr<const model::RobotDescription> description;
      if (!robot.empty()) {
        try {
          description = std::make_shared<const model::RobotDescription>(
              model::loadRobotDescription(robot.string()));
        } catch (const std::exception&) {
          description.reset();  // draw the placeholder rather than nothing
        }
      }
      try {
        drawer = std::make_unique<render::SceneDrawer>(description);
      } catch (const std::exception&) {
        drawer = std::make_unique<render::SceneDrawer>(nullptr);
      }
      drawer_robot = robot;
    }
    drawer->fill(*snap, list);
    info.version = snap->step ^ (reinterpret_cast<std::uintptr_t>(snap.get()) << 20);
    info.step = snap->step;
    info.follow_target = snap->base.position.cast<float>();
    info.follow_target.z() = std::max(0.6f, info.follow_target.z() - 0.1f);
    return true;
  }
};

RenderStream::RenderStream(RenderStreamOptions options, const core::SnapshotBuffer& snapshots,
                           ViewerService& viewer)
    : impl_(std::make_unique<Impl>(snapshots, viewer)) {
  Impl* d = impl_.get();
  d->loop = std::make_unique<render::RenderLoop>(
      options.render,
      [d](render::DrawList& list, render::FrameInfo& info) { return d->fill(list, info); },
      [d](const std::vector<std::uint8_t>& jpeg, std::uint64_t step) {
        d->viewer.publish_frame(jpeg, step);
      },
      [d] { return d->viewer.clients() > 0; });
  render::RenderLoop* loop = d->loop.get();
  viewer.set_camera_handler([loop](const CameraRequest& r) {
    if (r.reset) loop->reset_camera();
    if (r.d_azimuth != 0.0f || r.d_elevation != 0.0f) loop->orbit(r.d_azimuth, r.d_elevation);
    if (r.zoom != 1.0f) loop->zoom(r.zoom);
    if (r.follow) loop->set_follow(*r.follow);
  });
}

RenderStream::~RenderStream() {
  impl_->viewer.set_camera_handler(nullptr);
  impl_->loop.reset();
}

std::unique_ptr<RenderStream> try_start_render_stream(const core::SnapshotBuffer& snapshots,
                                                      ViewerService& viewer,
                                                      const RenderStreamOptions& options) {
  try {
    auto stream = std::make_unique<RenderStream>(options, snapshots, viewer);
    std::cerr << "corniche: rendering " << options.render.width << "x" << options.render.height
              << " at " << options.render.fps << " fps with " << stream->gl_info() << "\n";
    return stream;
  } catch (const std::exception& e) {
    std::cerr << "corniche: no frames for the viewer: " << e.what() << "\n";
    return nullptr;
  }
}

std::unique_ptr<RenderStream> try_start_render_stream(const core::SnapshotBuffer& snapshots,
                                                      ViewerService& viewer) {
  RenderStreamOptions options;
  try {
    options = RenderStreamOptions::from_env();
  } catch (const std::exception& e) {
    std::cerr << "corniche: no frames for the viewer: " << e.what() << "\n";
    return nullptr;
  }
  return try_start_render_stream(snapshots, viewer, options);
}

render::RenderStats RenderStream::stats() const {
  return impl_->loop->stats();
}
std::string RenderStream::gl_info() const {
  return impl_->loop->gl_info();
}

}  // namespace corniche::http
