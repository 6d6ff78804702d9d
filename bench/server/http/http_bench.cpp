// Viewer streaming figures on loopback:
// - BM_FrameLatency: wall time from the end of rendering (the frame header's capture time) to
//   the frame fully received by a WebSocket client, with the real render stream (640x480,
//   OSMesa) over a synthetic simulation; target <= 50 ms. render+encode ms are counters.
// - BM_RealtimeFactor/clients:N: a CPU-bound stand-in simulation publishing a snapshot every
//   step as fast as it can, with N browsers (WebSocket clients acknowledging every frame)
//   connected to the viewer + render stream; counter rtf = simulated time / wall time.
// - BM_ServerRealtimeFactor/clients:N: the same with the real server loop (Bullet + whole-body
//   controller walking `flat`) instead of the stand-in.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <fstream>
#include <thread>

#ifdef CORNICHE_WITH_WORLDS
#include "server/core/loop.hpp"
#include "server/core/world_factory.hpp"
#endif
#include "server/http/render_stream.hpp"
#include "server/http/viewer.hpp"
#include "tests/server/http/synthetic_sim.hpp"
#include "tests/server/http/ws_test_client.hpp"

namespace {

using namespace corniche;
using namespace std::chrono_literals;

double wall_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(system_clock::now().time_since_epoch()).count();
}

http::ViewerOptions viewer_options() {
  http::ViewerOptions o;
  o.http.port = 0;
  o.http.web_root = CORNICHE_SOURCE_DIR "/web";
  o.scenes = {"carry"};
  return o;
}

// A browser stand-in: reads everything, acknowledges every frame.
class Reader {
 public:
  explicit Reader(int port) : ws_(port) {
    thread_ = std::thread([this] {
      while (!stop_) {
        auto m = ws_.receive(100ms);
        if (m && m->opcode == 2) {
          ++frames_;
          ws_.send(R"({"type":"frame_ack"})");
        }
      }
    });
  }
  ~Reader() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t frames() const { return frames_; }

 private:
  http::testing::WsClient ws_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

void BM_FrameLatency(benchmark::State& state) {
  core::SnapshotBuffer snapshots;
  core::CommandQueue commands;
  http::testing::SyntheticSim sim(snapshots, commands, nullptr);
  http::ViewerService viewer(viewer_options(), snapshots, commands, nullptr, nullptr);
  http::RenderStream stream({}, snapshots, viewer);
  http::testing::WsClient ws(viewer.port());
  for (auto _ : state) {
    for (;;) {
      auto m = ws.receive(5s);
      if (!m) {
        state.SkipWithError("no frame");
        return;
      }
      if (m->opcode != 2) continue;
      double capture;
      std::memcpy(&capture, m->data.data() + 16, sizeof capture);
      state.SetIterationTime((wall_ms() - capture) / 1000.0);
      ws.send(R"({"type":"frame_ack"})");
      break;
    }
  }
  const auto st = stream.stats();
  state.counters["render_ms"] = st.render_ms;
  state.counters["encode_ms"] = st.encode_ms;
}
BENCHMARK(BM_FrameLatency)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(100);

// Busy work standing in for one physics + control step (about 0.2 ms here).
double step_work(double x) {
  for (int i = 0; i < 20000; ++i) x = x * 1.0000001 + 1e-9;
  return x;
}

void BM_RealtimeFactor(benchmark::State& state) {
  const int clients = static_cast<int>(state.range(0));
  core::SnapshotBuffer snapshots;
  core::CommandQueue commands;
  auto scene = http::testing::synthetic_scene();
  auto stances = http::testing::synthetic_stances(0);
  snapshots.publish(http::testing::synthetic_snapshot(0, 0.001, stances, scene));
  http::ViewerService viewer(viewer_options(), snapshots, commands, nullptr, nullptr);
  http::RenderStream stream({}, snapshots, viewer);
  std::vector<std::unique_ptr<Reader>> readers;
  for (int i = 0; i < clients; ++i) readers.push_back(std::make_unique<Reader>(viewer.port()));
  std::this_thread::sleep_for(300ms);
  double rtf = 0, x = 1;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t step = 0;
    while (std::chrono::steady_clock::now() - t0 < 3s) {
      x = step_work(x);
      snapshots.publish(http::testing::synthetic_snapshot(++step, 0.001, stances, scene));
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rtf = step * 0.001 / wall;
  }
  benchmark::DoNotOptimize(x);
  std::uint64_t frames = 0;
  for (auto& r : readers) frames += r->frames();
  state.counters["rtf"] = rtf;
  state.counters["frames_per_client_per_s"] = clients ? frames / 3.0 / clients : 0.0;
}
BENCHMARK(BM_RealtimeFactor)
    ->ArgName("clients")
    ->Arg(0)
    ->Arg(4)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

#ifdef CORNICHE_WITH_WORLDS
// The real server loop: corniche-server's world (Bullet plant + whole-body controller) walking
// `flat` as fast as it can for kSimSeconds, with the viewer and the render stream (frames only
// while a browser is connected) and N browsers acknowledging every frame. Manual time = the
// run's wall time; counter rtf = simulated time / wall time (RunResult::realtime_factor).
void BM_ServerRealtimeFactor(benchmark::State& state) {
  constexpr double kSimSeconds = 4.0;
  const int clients = static_cast<int>(state.range(0));
  core::WorldSpec spec;
  spec.assets_dir = CORNICHE_SOURCE_DIR "/assets";
  core::LoopConfig cfg;
  cfg.clock = core::ClockMode::Fast;
  cfg.duration_s = kSimSeconds;
  double rtf = 0.0, frames_per_s = 0.0;
  for (auto _ : state) {
    core::Loop loop(cfg, core::make_world_factory(spec),
                    core::resolve_scene("flat", spec.assets_dir));
    http::ViewerService viewer(viewer_options(), loop.snapshots(), loop.commands(), &loop.events(),
                               nullptr);
    http::RenderStream stream({}, loop.snapshots(), viewer);
    std::vector<std::unique_ptr<Reader>> readers;
    for (int i = 0; i < clients; ++i) readers.push_back(std::make_unique<Reader>(viewer.port()));
    std::this_thread::sleep_for(300ms);  // connected and served before the run starts
    const core::RunResult r = loop.run();
    state.SetIterationTime(r.wall_s);
    rtf = r.realtime_factor;
    std::uint64_t frames = 0;
    for (auto& reader : readers) frames += reader->frames();
    frames_per_s = clients > 0 ? static_cast<double>(frames) / r.wall_s / clients : 0.0;
  }
  state.counters["rtf"] = rtf;
  state.counters["frames_per_client_per_s"] = frames_per_s;
}
BENCHMARK(BM_ServerRealtimeFactor)
    ->ArgName("clients")
    ->Arg(0)
    ->Arg(4)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);
#endif

}  // namespace

BENCHMARK_MAIN();
