// corniche-server: the simulation with its controllers, served over DDS (and HTTP).
// See "Command-line contract" in docs/architecture.md; every flag is listed by --help.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "control/wholebody/config_file.hpp"
#include "proto/dds.hpp"
#include "server/core/controller_config.hpp"
#include "server/core/journal.hpp"
#include "server/core/loop.hpp"
#include "server/core/report.hpp"
#include "server/core/world_factory.hpp"
#include "server/dds/bridge.hpp"
#ifdef CORNICHE_WITH_HTTP
#include "server/http/render_stream.hpp"
#include "server/http/viewer.hpp"
#endif

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) {
  g_stop = true;
}

void install_signals() {
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace corniche;
  CLI::App app{"corniche-server: humanoid multi-contact simulation served over DDS"};
  std::string robot, scene = "flat", instance = "corniche", clock = "realtime", bind = "127.0.0.1";
  std::string report, journal, replay, controller = "wholebody", assets = CORNICHE_ASSETS_DIR;
  std::string web_root = CORNICHE_WEB_DIR;
  int domain = 0, http = 8080;
  bool until_done = false, no_joint_states = false;
  double duration = 0.0, state_rate = 100.0;
  app.add_option("--robot", robot, "robot description YAML (default: the one the scene names)");
  app.add_option("--scene", scene, "scene file, or a name under assets/scenes")
      ->capture_default_str();
  app.add_option("--instance", instance, "instance name clients address ([A-Za-z0-9_-])")
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--clock", clock, "realtime | fast (as fast as possible) | stepped")
      ->check(CLI::IsMember({"realtime", "fast", "stepped"}))
      ->capture_default_str();
  app.add_option("--http", http,
                 "HTTP/WebSocket viewer port on --bind; 0 turns HTTP and rendering off")
      ->capture_default_str();
  app.add_option("--bind", bind, "HTTP bind address")->capture_default_str();
  app.add_flag(
      "--until-done", until_done,
      "run the stance sequence to its end, then exit: 0 if it completed without a fall, 1 if "
      "not");
  app.add_option("--report", report, "write the run's figures to this JSON file at exit");
  app.add_option("--duration", duration, "stop after this many seconds of simulated time");
  app.add_option("--journal", journal, "write every applied command with its tick to this file");
  std::string lz_csv;
  app.add_option("--lz-csv", lz_csv,
                 "write L̇z of the whole body and of the preview per step to this CSV (Fig. 5): "
                 "t,lz_dot_wholebody,lz_dot_preview,stance,held");
  app.add_option("--replay", replay,
                 "re-apply a journal at its ticks (exit 1 if the final state differs)");
  app.add_option("--state-rate", state_rate,
                 "state publication rate, Hz of sim time (<= physics rate)")
      ->capture_default_str();
  app.add_option("--controller", controller,
                 "wholebody | hold (hold the initial posture) | FILE.yaml: the whole-body "
                 "controller with the weights, gains, dampers and rates of FILE (every key "
                 "optional; assets/controller/README.md). Precedence: defaults < the robot "
                 "description's controller: section < FILE < --wbc-period")
      ->capture_default_str();
  std::string joint_mode = "pd";
  app.add_option("--joint-mode", joint_mode,
                 "pd: joint position commands to the robot's PD loop (the paper's); torque: the "
                 "QP's torques applied alone (forces wbc_period_steps 1, internal_joint_state "
                 "false)")
      ->check(CLI::IsMember({"pd", "torque"}))
      ->capture_default_str();
  bool print_controller_config = false;
  app.add_flag("--print-controller-config", print_controller_config,
               "print the whole-body configuration this run would use (defaults, robot section, "
               "--controller FILE, --wbc-period) as a controller file to edit, then exit");
  int wbc_period = 0;
  app.add_option("--wbc-period", wbc_period,
                 "whole-body QP every N physics steps, over the configuration's "
                 "wbc_period_steps (default 1; the joint command is integrated at the physics "
                 "rate in between)")
      ->check(CLI::Range(1, 100));
  app.add_flag("--no-joint-states", no_joint_states, "do not publish rt/joint_states");
  app.add_option("--assets", assets, "assets folder (scenes/<name>.yaml)")->capture_default_str();
  app.add_option("--web-root", web_root, "folder served over HTTP")->capture_default_str();
  // Frames for the viewer; each flag wins over its environment variable (same checks).
  std::string render_backend, render_size, render_fps, jpeg_quality;
  app.add_option(
      "--render-backend", render_backend,
      "offscreen renderer: osmesa | egl (default $CORNICHE_RENDER_BACKEND, else osmesa)");
  app.add_option("--render-size", render_size,
                 "frame size WxH, 16..4096 each (default $CORNICHE_RENDER_SIZE, else 640x480)");
  app.add_option("--render-fps", render_fps,
                 "frames per second, 1..120 (default $CORNICHE_RENDER_FPS, else 30)");
  app.add_option("--jpeg-quality", jpeg_quality,
                 "JPEG quality, 1..100 (default $CORNICHE_JPEG_QUALITY, else 80)");
  CLI11_PARSE(app, argc, argv);

  if (!proto::valid_instance_name(instance)) {
    std::cerr << "corniche-server: --instance '" << instance
              << "': use 1-64 characters from [A-Za-z0-9_-]\n";
    return 2;
  }
#ifdef CORNICHE_WITH_HTTP
  http::RenderStreamOptions render_options;
  try {
    render_options = http::RenderStreamOptions::from_env();
    if (!render_backend.empty()) render_options.set_backend(render_backend, "--render-backend");
    if (!render_size.empty()) render_options.set_size(render_size, "--render-size");
    if (!render_fps.empty()) render_options.set_fps(render_fps, "--render-fps");
    if (!jpeg_quality.empty()) render_options.set_jpeg_quality(jpeg_quality, "--jpeg-quality");
  } catch (const std::invalid_argument& e) {
    std::cerr << "corniche-server: " << e.what() << "\n";
    return 2;
  }
#else
  if (!render_backend.empty() || !render_size.empty() || !render_fps.empty() ||
      !jpeg_quality.empty())
    spdlog::info("built without HTTP: the render flags are ignored");
#endif
  try {
    core::LoopConfig cfg;
    cfg.clock = *core::clock_mode_from_string(clock);
    cfg.state_rate_hz = state_rate;
    cfg.duration_s = duration;
    cfg.until_done = until_done;
    cfg.journal = journal;
    cfg.lz_csv = lz_csv;
    std::optional<core::Journal> replayed;
    if (!replay.empty()) {
      replayed = core::read_journal(replay);
      if (!replayed->end_tick) {
        throw std::runtime_error(replay +
                                 ": the journal has no end line (the run did not exit cleanly)");
      }
      scene = replayed->header.scene;
      if (!replayed->header.robot.empty()) robot = replayed->header.robot;
      // the joints must be driven as they were when the journal's ticks were recorded
      if (app.count("--joint-mode") && joint_mode != replayed->header.joint_mode)
        throw std::runtime_error(replay + ": the journal was recorded with --joint-mode " +
                                 replayed->header.joint_mode + ", not " + joint_mode);
      joint_mode = replayed->header.joint_mode;
      cfg.end_tick = *replayed->end_tick;
      cfg.until_done = false;
      cfg.duration_s = 0.0;
      // a replay paces like the original only if asked to; it never waits for step requests
      if (!app.count("--clock") || cfg.clock == core::ClockMode::Stepped) {
        cfg.clock = core::ClockMode::Fast;
      }
    }
    cfg.robot_file = robot;
    cfg.joint_mode = joint_mode;

    core::WorldSpec spec;
    spec.robot = robot;
    spec.brain = controller == "hold" ? core::BrainKind::Hold : core::BrainKind::Wholebody;
    spec.assets_dir = assets;
    if (controller != "hold" && controller != "wholebody") {
      if (!std::filesystem::is_regular_file(controller))
        throw std::runtime_error("--controller '" + controller +
                                 "': not wholebody or hold, and no such controller file");
      spec.controller_sources.file = controller;
    }
    if (app.count("--wbc-period")) spec.controller_sources.wbc_period_steps = wbc_period;
    if (joint_mode == "torque") {
      spec.joint_mode = sim::JointMode::Torque;
      spec.controller_sources.torque_mode = true;
    }
    if (replayed && !replayed->header.controller.empty()) {
      // the recorded configuration is the one that produced the journal's ticks
      if (!spec.controller_sources.file.empty() || app.count("--wbc-period"))
        throw std::runtime_error(replay +
                                 ": the journal records its controller configuration; a replay "
                                 "takes no --controller FILE or --wbc-period");
      spec.controller_sources.journal_text = replayed->header.controller;
    }
    // the journal names the resolved scene file, so a replay does not depend on the folder
    const std::filesystem::path scene_file = core::resolve_scene(scene, spec.assets_dir);
    // this run's whole-body configuration (each world resolves it the same way for its robot)
    const core::ResolvedController resolved = core::resolve_controller_config(
        spec.controller_sources, core::robot_file_for(spec, scene_file));
    if (print_controller_config) {
      std::cout << "# corniche-server --print-controller-config: layers";
      for (const std::string& l : resolved.layers)
        std::cout << (&l == &resolved.layers[0] ? " " : " < ") << l;
      std::cout << "\n" << wholebody::write_controller_config(resolved.config);
      return 0;
    }
    for (const std::string& o : resolved.overridden)
      spdlog::warn("--joint-mode torque: {} (the QP must run on the measured state every step)", o);
    nlohmann::json report_extra{
        {"joint_mode", joint_mode},
        {"brain", spec.brain == core::BrainKind::Hold ? "hold" : "wholebody"}};
    if (spec.brain == core::BrainKind::Wholebody) {
      cfg.controller_text = wholebody::write_controller_config(resolved.config);
      report_extra["controller"] = core::controller_json(resolved.config);
      report_extra["controller_layers"] = resolved.layers;
    }
    core::Loop loop(cfg, core::make_world_factory(spec), scene_file);
    if (replayed) loop.schedule(replayed->entries);

    dds::BridgeOptions bo;
    bo.instance = instance;
    bo.domain = static_cast<dds_domainid_t>(domain);
    bo.joint_states = !no_joint_states;
    dds::Bridge bridge(bo, loop.snapshots(), loop.commands(), loop.events());

#ifdef CORNICHE_WITH_HTTP
    std::unique_ptr<http::ViewerService> viewer;
    std::unique_ptr<http::RenderStream> frames;  // declared after the viewer: stops first
    if (http != 0) {
      http::ViewerOptions vo;
      vo.http.bind_address = bind;
      vo.http.port = http;
      vo.http.web_root = web_root;
      vo.instance = instance;
      viewer = std::make_unique<http::ViewerService>(vo, loop.snapshots(), loop.commands(),
                                                     &loop.events(), nullptr);
      spdlog::info("viewer on http://{}:{}/", bind, viewer->port());
      frames = http::try_start_render_stream(loop.snapshots(), *viewer, render_options);
    }
#else
    if (http != 0) spdlog::info("built without HTTP: --http {} ignored", http);
#endif

    install_signals();
    spdlog::info("corniche-server '{}' on DDS domain {}: scene {}, clock {}", instance, domain,
                 scene, clock);
    loop.start();
    while (!loop.finished()) {
      if (g_stop) loop.request_stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const core::RunResult result = loop.wait();
    spdlog::info("stopped ({}): {} ticks, sim {:.3f} s, realtime factor {:.2f}, hash {}",
                 result.stop_reason, result.ticks, result.sim_time_s, result.realtime_factor,
                 result.state_hash);
    if (!report.empty()) core::write_report(report, result, report_extra);
    if (replayed) {
      if (replayed->state_hash && *replayed->state_hash != result.state_hash) {
        std::cerr << "corniche-server: replay diverged: final state hash " << result.state_hash
                  << ", journal " << *replayed->state_hash << "\n";
        return 1;
      }
      std::cout << "replay reproduced the run: " << result.state_hash << "\n";
    }
    if (until_done && (!result.completed || result.fell)) return 1;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "corniche-server: " << e.what() << "\n";
    return 2;
  }
}
