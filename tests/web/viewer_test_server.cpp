// A small server for the browser test while (or where) corniche-server is not available: the
// real viewer service and render stream over a synthetic simulation thread and the real
// command queue. Prints "listening on <port>" once ready; stops on SIGTERM/SIGINT or stdin EOF.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "server/http/render_stream.hpp"
#include "server/http/viewer.hpp"
#include "tests/server/http/synthetic_sim.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace corniche;
  std::string web_root, backend = "osmesa";
  int port = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--web-root")
      web_root = argv[i + 1];
    else if (k == "--port")
      port = std::stoi(argv[i + 1]);
    else if (k == "--backend")
      backend = argv[i + 1];
    else {
      std::cerr << "usage: viewer_test_server --web-root DIR [--port N] [--backend osmesa|egl]\n";
      return 2;
    }
  }
  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  try {
    core::SnapshotBuffer snapshots;
    core::CommandQueue commands;
    core::EventLog events;
    http::testing::SyntheticSim sim(snapshots, commands, &events);
    http::ViewerOptions vo;
    vo.http.port = port;
    vo.http.web_root = web_root;
    vo.instance = "viewer-test";
    vo.scenes = {"flat", "carry"};
    http::ViewerService viewer(vo, snapshots, commands, &events, nullptr);
    http::RenderStreamOptions ro = http::RenderStreamOptions::from_env();
    if (auto b = render::parse_backend(backend)) ro.render.backend = *b;
    http::RenderStream stream(ro, snapshots, viewer);
    std::cout << "listening on " << viewer.port() << " (" << stream.gl_info() << ")" << std::endl;
    // Stop when asked, or when the parent closes our stdin.
    std::thread stdin_watch([] {
      std::string line;
      while (std::getline(std::cin, line)) {
      }
      g_stop = 1;
    });
    stdin_watch.detach();
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto st = stream.stats();
    std::cout << "frames " << st.frames << ", render " << st.render_ms << " ms, encode "
              << st.encode_ms << " ms" << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "viewer_test_server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
