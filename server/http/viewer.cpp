#include "server/http/viewer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "server/core/command_json.hpp"
#include "server/http/viewer_json.hpp"

namespace corniche::http {
namespace {

using nlohmann::json;

double wall_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(system_clock::now().time_since_epoch()).count();
}

}  // namespace

struct ViewerService::Impl {
  ViewerOptions options;
  const core::SnapshotBuffer& snapshots;
  core::CommandQueue& commands;
  const core::EventLog* events;
  std::mutex camera_mutex;
  std::function<void(const CameraRequest&)> camera;
  std::shared_ptr<HttpServer> server;

  std::thread ticker;
  std::atomic<bool> stopping{false};
  std::atomic<std::uint64_t> frame_seq{0}, states{0}, submitted{0}, errors{0};

  // The latest messages a late joiner is sent (guarded by cache_mutex).
  std::mutex cache_mutex;
  std::string stances_msg, plan_msg;
  std::shared_ptr<const std::string> state_msg;

  // Ticker-thread state.
  const void* last_stances = nullptr;
  const void* last_plan = nullptr;
  std::uint64_t event_cursor = 0;
  double prev_time = -1.0, prev_lz = 0.0;
  std::optional<double> ldot_wholebody;

  Impl(ViewerOptions o, const core::SnapshotBuffer& s, core::CommandQueue& c,
       const core::EventLog* e, std::function<void(const CameraRequest&)> cam)
      : options(std::move(o)), snapshots(s), commands(c), events(e), camera(std::move(cam)) {
    if (events) event_cursor = events->next_seq();
    if (options.scenes.empty()) {
      namespace fs = std::filesystem;
      const fs::path dir = options.scenes_dir.empty()
                               ? options.http.web_root / ".." / "assets" / "scenes"
                               : options.scenes_dir;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.path().extension() == ".yaml") options.scenes.push_back(e.path().stem().string());
      std::sort(options.scenes.begin(), options.scenes.end());
    }
  }

  void error(ClientId client, const json& msg, const std::string& code,
             const std::string& message) {
    ++errors;
    json e{{"type", "error"}, {"code", code}, {"message", message}};
    if (msg.is_object() && msg.contains("id")) e["id"] = msg["id"];
    server->send(client, e.dump());
  }

  void join(ClientId client) {
    json hello{{"type", "hello"},
               {"protocol", kProtocolVersion},
               {"server", "corniche"},
               {"instance", options.instance},
               {"client_id", client},
               {"scenes", options.scenes},
               {"max_message_bytes", options.http.max_message_bytes}};
    server->send(client, hello.dump());
    std::lock_guard lock(cache_mutex);
    if (!stances_msg.empty()) server->send(client, stances_msg);
    if (!plan_msg.empty()) server->send(client, plan_msg);
    if (state_msg) server->send(client, *state_msg);
  }

  void dispatch(ClientId client, std::string_view text) {
    const json msg = json::parse(text.begin(), text.end(), nullptr, false);
    if (msg.is_discarded()) return error(client, json(), "bad_json", "message is not JSON");
    if (!msg.is_object()) return error(client, msg, "not_object", "message must be an object");
    if (!msg.contains("type") || !msg["type"].is_string())
      return error(client, msg, "missing_type", "message has no string 'type'");
    const std::string type = msg["type"].get<std::string>();
    if (type == "frame_ack") {
      server->frame_acknowledged(client);
    } else if (type == "command") {
      submit(client, msg);
    } else if (type == "camera") {
      camera_request(client, msg);
    } else if (type == "hello") {
      if (!msg.contains("protocol") || !msg["protocol"].is_number_integer() ||
          msg["protocol"].get<int>() != kProtocolVersion)
        return error(client, msg, "unsupported_protocol",
                     "this server speaks protocol " + std::to_string(kProtocolVersion));
    } else if (type == "ping") {
      json pong{{"type", "pong"}, {"server_ms", wall_ms()}};
      if (msg.contains("t")) pong["t"] = msg["t"];
      server->send(client, pong.dump());
    } else {
      error(client, msg, "unknown_type", "unknown message type '" + type + "'");
    }
  }

  static std::string reply_message(const core::Reply& r) {
    json j = core::to_json(r);
    j["type"] = "reply";
    return j.dump();
  }

  void submit(ClientId client, const json& msg) {
    // The same JSON form as the journal and the client's --json (server/core/command_json).
    core::Command cmd;
    try {
      cmd = core::command_from_json(msg);
    } catch (const core::CommandJsonError& e) {
      if (msg.contains("id") && msg["id"].is_number_unsigned())
        cmd.id = msg["id"].get<std::uint64_t>();
      ++errors;
      server->send(client, reply_message(core::reject(cmd, core::ReplyCode::InvalidArgument,
                                                      e.field(), e.what())));
      return;
    }
    cmd.client = "web:" + std::to_string(client);
    ++submitted;
    // The reply comes from the simulation thread (or at once on a field rejection).
    std::weak_ptr<HttpServer> weak = server;
    commands.submit(std::move(cmd), [weak, client](const core::Reply& r) {
      if (auto s = weak.lock()) s->send(client, reply_message(r));
    });
  }

  void camera_request(ClientId client, const json& msg) {
    CameraRequest r;
    auto finite = [](const json& j) { return j.is_number() && std::isfinite(j.get<double>()); };
    if (msg.contains("orbit")) {
      const json& o = msg["orbit"];
      if (!o.is_array() || o.size() != 2 || !finite(o[0]) || !finite(o[1]))
        return error(client, msg, "bad_field", "orbit must be [d_azimuth, d_elevation] in rad");
      r.d_azimuth = o[0].get<float>();
      r.d_elevation = o[1].get<float>();
    }
    if (msg.contains("zoom")) {
      if (!finite(msg["zoom"]) || msg["zoom"].get<double>() <= 0)
        return error(client, msg, "bad_field", "zoom must be a positive factor");
      r.zoom = msg["zoom"].get<float>();
    }
    if (msg.contains("follow")) {
      if (!msg["follow"].is_boolean())
        return error(client, msg, "bad_field", "follow must be true or false");
      r.follow = msg["follow"].get<bool>();
    }
    if (msg.contains("reset")) {
      if (!msg["reset"].is_boolean())
        return error(client, msg, "bad_field", "reset must be true or false");
      r.reset = msg["reset"].get<bool>();
    }
    std::lock_guard lock(camera_mutex);
    if (camera) camera(r);
  }

  void tick() {
    const auto snap = snapshots.latest();
    if (!snap) return;
    if (snap->stances && snap->stances.get() != last_stances) {
      last_stances = snap->stances.get();
      std::string m = stances_to_json(*snap->stances).dump();
      server->broadcast(m);
      std::lock_guard lock(cache_mutex);
      stances_msg = std::move(m);
    }
    if (snap->plan && snap->plan.get() != last_plan) {
      last_plan = snap->plan.get();
      std::string m = plan_to_json(*snap->plan).dump();
      server->broadcast(m);
      std::lock_guard lock(cache_mutex);
      plan_msg = std::move(m);
    }
    if (events) {
      std::vector<core::Event> fresh;
      events->since(event_cursor, fresh);
      for (const auto& e : fresh) server->broadcast(event_to_json(e).dump());
    }
    // L̇z of the whole body by finite differences between ticks (reset when time goes back).
    const double lz = snap->momentum[5];
    if (snap->sim_time < prev_time) ldot_wholebody.reset();
    if (snap->sim_time > prev_time && prev_time >= 0.0)
      ldot_wholebody = (lz - prev_lz) / (snap->sim_time - prev_time);
    if (snap->sim_time != prev_time) {
      prev_time = snap->sim_time;
      prev_lz = lz;
    }
    StateExtras extras;
    extras.ldot_z_wholebody = ldot_wholebody;
    if (snap->plan) plan_at(*snap->plan, snap->sim_time, extras);
    auto m = std::make_shared<const std::string>(state_to_json(*snap, extras).dump());
    server->publish_state(m);
    ++states;
    std::lock_guard lock(cache_mutex);
    state_msg = std::move(m);
  }

  void run_ticker() {
    const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(1.0 / std::max(1.0, options.state_hz)));
    auto next = std::chrono::steady_clock::now();
    while (!stopping) {
      tick();
      next += period;
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now;  // fell behind: do not burst
      std::this_thread::sleep_until(next);
    }
  }
};

ViewerService::ViewerService(ViewerOptions options, const core::SnapshotBuffer& snapshots,
                             core::CommandQueue& commands, const core::EventLog* events,
                             std::function<void(const CameraRequest&)> camera)
    : impl_(std::make_shared<Impl>(std::move(options), snapshots, commands, events,
                                   std::move(camera))) {
  Impl* d = impl_.get();
  d->server = std::make_shared<HttpServer>(
      d->options.http, [d](ClientId c, std::string_view text) { d->dispatch(c, text); },
      [d](ClientId c) { d->join(c); });
  d->ticker = std::thread([d] { d->run_ticker(); });
}

ViewerService::~ViewerService() {
  impl_->stopping = true;
  if (impl_->ticker.joinable()) impl_->ticker.join();
  // Replies still in flight hold only a weak reference to the server.
  impl_->server.reset();
}

int ViewerService::port() const {
  return impl_->server->port();
}

void ViewerService::set_camera_handler(std::function<void(const CameraRequest&)> camera) {
  std::lock_guard lock(impl_->camera_mutex);
  impl_->camera = std::move(camera);
}

void ViewerService::publish_frame(const std::vector<std::uint8_t>& jpeg, std::uint64_t step) {
  impl_->server->publish_frame(
      std::make_shared<const Frame>(make_frame(++impl_->frame_seq, wall_ms(), step, jpeg)));
}

std::size_t ViewerService::clients() const {
  return impl_->server->stats().clients;
}

ViewerStats ViewerService::stats() const {
  ViewerStats s;
  s.http = impl_->server->stats();
  s.states_published = impl_->states;
  s.commands_submitted = impl_->submitted;
  s.errors_sent = impl_->errors;
  return s;
}

}  // namespace corniche::http
