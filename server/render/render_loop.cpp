#include "server/render/render_loop.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include "server/render/jpeg.hpp"

namespace corniche::render {

struct RenderLoop::Impl {
  RenderLoopOptions options;
  Fill fill;
  Sink sink;
  Demand demand;

  mutable std::mutex mutex;  // guards camera, follow, camera_version, stats, info
  std::condition_variable wake;
  Camera cam;
  bool follow = true;
  std::uint64_t camera_version = 0;
  RenderStats stats;
  std::string info;
  bool stopping = false;
  std::thread thread;

  void run(std::promise<void>& started) {
    std::unique_ptr<Renderer> renderer;
    JpegEncoder encoder;
    try {
      renderer = make_renderer(options.backend, options.width, options.height);
    } catch (...) {
      started.set_exception(std::current_exception());
      return;
    }
    {
      std::lock_guard lock(mutex);
      info = renderer->gl_info();
    }
    started.set_value();

    DrawList list;
    std::vector<std::uint8_t> jpeg;
    std::uint64_t drawn_version = ~0ull, drawn_camera = ~0ull;
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / std::max(0.5, options.fps)));
    auto next = std::chrono::steady_clock::now();
    for (;;) {
      {
        std::unique_lock lock(mutex);
        wake.wait_until(lock, next, [&] { return stopping; });
        if (stopping) return;
      }
      next = std::max(next + period, std::chrono::steady_clock::now());
      if (demand && !demand()) {
        drawn_version = ~0ull;  // redraw as soon as someone watches again
        continue;
      }
      list.clear();
      FrameInfo frame;
      if (!fill(list, frame)) continue;
      Camera view;
      std::uint64_t cam_version;
      {
        std::lock_guard lock(mutex);
        if (follow) cam.target = frame.follow_target;
        view = cam;
        cam_version = camera_version;
      }
      // Nothing moved and the camera did not change: the last frame is still right.
      if (frame.version == drawn_version && cam_version == drawn_camera) continue;
      const auto t0 = std::chrono::steady_clock::now();
      const Image& image = renderer->render(list, view);
      const auto t1 = std::chrono::steady_clock::now();
      encoder.encode(image, options.jpeg_quality, jpeg);
      const auto t2 = std::chrono::steady_clock::now();
      drawn_version = frame.version;
      drawn_camera = cam_version;
      {
        std::lock_guard lock(mutex);
        const double n = static_cast<double>(++stats.frames);
        const double r = std::chrono::duration<double, std::milli>(t1 - t0).count();
        const double e = std::chrono::duration<double, std::milli>(t2 - t1).count();
        stats.render_ms += (r - stats.render_ms) / n;
        stats.encode_ms += (e - stats.encode_ms) / n;
      }
      sink(jpeg, frame.step);
    }
  }

  template <class F>
  void edit_camera(F&& f) {
    std::lock_guard lock(mutex);
    f();
    ++camera_version;
  }
};

RenderLoop::RenderLoop(RenderLoopOptions options, Fill fill, Sink sink, Demand demand)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->fill = std::move(fill);
  impl_->sink = std::move(sink);
  impl_->demand = std::move(demand);
  impl_->cam = impl_->options.camera;
  impl_->follow = impl_->options.follow;
  std::promise<void> started;
  auto ready = started.get_future();
  impl_->thread = std::thread([this, &started] { impl_->run(started); });
  try {
    ready.get();
  } catch (...) {
    impl_->thread.join();
    throw;
  }
}

RenderLoop::~RenderLoop() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  impl_->thread.join();
}

void RenderLoop::orbit(float d_azimuth, float d_elevation) {
  impl_->edit_camera([&] { impl_->cam.orbit(d_azimuth, d_elevation); });
}
void RenderLoop::zoom(float factor) {
  impl_->edit_camera([&] { impl_->cam.zoom(factor); });
}
void RenderLoop::set_follow(bool follow) {
  impl_->edit_camera([&] { impl_->follow = follow; });
}
void RenderLoop::reset_camera() {
  impl_->edit_camera([&] {
    impl_->cam = impl_->options.camera;
    impl_->follow = impl_->options.follow;
  });
}
Camera RenderLoop::camera() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->cam;
}
RenderStats RenderLoop::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}
std::string RenderLoop::gl_info() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->info;
}

}  // namespace corniche::render
