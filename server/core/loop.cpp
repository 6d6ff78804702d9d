#include "server/core/loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>

#include "control/scene/geometry.hpp"

namespace corniche::core {

namespace {

using Clock = std::chrono::steady_clock;

void fnv(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}

void fnv_pose(std::uint64_t& h, const scene::Pose& p) {
  fnv(h, p.position.data(), 3 * sizeof(double));
  fnv(h, p.orientation.coeffs().data(), 4 * sizeof(double));
}

// Friction cone and CoP polygon of a loaded contact (the friction_violation_ratio):
// |f_t| <= mu f_n about the robot surface's normal (its contact frame's z, from the environment
// into the robot: a terrain's surface normal, or the side of a box a palm squeezes), mu the
// smaller of the robot surface's and the terrain element's or object's (what the simulator
// combines and the stances plan with: control/stance/from_scene.cpp), with a small slack for
// the simulator's solver; and the centre
// of pressure inside the surface's polygon, with the closed-loop tests' 1 cm slack
// (wholebody::wrench_in_contact_cone at tol 1e-3, tests/closed_loop/run_scene.hpp). Touches
// under kLoadedContact N (a sole landing or lifting) are not samples, as in those tests.
constexpr double kLoadedContact = 20.0;
constexpr double kCopMargin = 0.0101;  // m

/// -1: not a loaded contact sample; 0: inside its cone and polygon; 1: outside. `polygon`
/// (2 x n, the surface frame's x, y) may be empty: no CoP condition; `surface_mu` that of the
/// robot surface.
int outside_contact_cone(const scene::Scene& s, const ContactWrench& w,
                         const Eigen::Matrix2Xd& polygon, double surface_mu) {
  double mu = surface_mu;
  if (const scene::Terrain* t = s.find_terrain(w.environment_surface); t != nullptr)
    mu = std::min(mu, t->friction);
  else if (const scene::Object* o = s.find_object(w.environment_surface); o != nullptr)
    mu = std::min(mu, o->friction);
  const Eigen::Matrix3d R = w.pose.orientation.toRotationMatrix();
  const Eigen::Vector3d f = R.transpose() * w.force, m = R.transpose() * w.torque;
  const double fn = f.z();
  if (fn < kLoadedContact) return -1;
  if (f.head<2>().norm() > mu * fn * 1.01 + 1e-3) return 1;
  const Eigen::Vector2d cop(-m.y() / fn, m.x() / fn);  // about the frame origin
  return scene::inside_convex_polygon(cop, polygon, kCopMargin) ? 0 : 1;
}

}  // namespace

std::string state_hash(const PlantState& s) {
  std::uint64_t h = 14695981039346656037ull;
  fnv_pose(h, s.base);
  fnv(h, s.base_twist.data(), 6 * sizeof(double));
  fnv(h, s.q.data(), static_cast<std::size_t>(s.q.size()) * sizeof(double));
  fnv(h, s.dq.data(), static_cast<std::size_t>(s.dq.size()) * sizeof(double));
  for (const scene::Pose& p : s.object_poses) fnv_pose(h, p);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct Loop::Impl {
  Loop& self;
  LoopConfig config;
  WorldFactory factory;
  std::filesystem::path scene_file;
  World world;
  std::shared_ptr<const RobotLayout> layout;
  PlantState state;
  JointTargets targets;
  std::unique_ptr<JournalWriter> journal;
  std::FILE* lz_csv = nullptr;  // buffered by stdio: a row costs no allocation
  std::deque<JournalEntry> scheduled;
  std::vector<PendingCommand> pending;
  SnapshotPool pool;
  std::atomic<bool> stop{false};

  std::uint64_t tick = 0;  // physics steps since start
  std::uint64_t step = 0;  // physics steps since the last reset / scene load
  double dt = 0.001;
  std::uint64_t publish_every = 10;
  ClockMode clock = ClockMode::Realtime;
  bool paused = false;
  std::uint64_t steps_remaining = 0;  // a `step N` in progress
  bool dirty = true;                  // a snapshot is due regardless of the rate

  // pacing
  Clock::time_point rebase_time;
  std::uint64_t rebase_tick = 0;
  Clock::time_point window_time;
  std::uint64_t window_tick = 0;
  double realtime_factor = 0.0;

  // events and figures
  std::vector<bool> in_contact;  // per robot surface
  int last_stance = 0;
  std::string last_held;
  bool last_feasible = true, fell = false, done_reported = false;
  std::string fall_reason;
  double initial_height = 1.0, ground_z = 0.0;
  double com_err_sq = 0.0;
  std::uint64_t com_samples = 0, contact_steps = 0, cone_violations = 0;
  std::vector<Eigen::Matrix2Xd> surface_polygons;  // (n_surfaces) layout order, set at install

  Impl(Loop& s, LoopConfig c, WorldFactory f, const std::filesystem::path& file)
      : self(s), config(std::move(c)), factory(std::move(f)), scene_file(file) {
    install(factory(scene_file));
    clock = config.clock;
    if (!config.lz_csv.empty()) {
      lz_csv = std::fopen(config.lz_csv.c_str(), "w");
      if (lz_csv == nullptr)
        throw std::runtime_error(config.lz_csv.string() + ": cannot be written (--lz-csv)");
      std::fprintf(lz_csv, "t,lz_dot_wholebody,lz_dot_preview,stance,held\n");
    }
    if (!config.journal.empty()) {
      journal = std::make_unique<JournalWriter>(
          config.journal, JournalHeader{config.robot_file, scene_file.string(), dt,
                                        config.controller_text, config.joint_mode});
    }
  }

  ~Impl() {
    if (lz_csv != nullptr) std::fclose(lz_csv);
  }

  void install(World w) {
    world = std::move(w);
    layout = std::make_shared<const RobotLayout>(world.plant->layout());
    surface_polygons.assign(layout->surface_names.size(), Eigen::Matrix2Xd());
    for (std::size_t i = 0; i < surface_polygons.size() && i < layout->surface_polygons.size();
         ++i) {
      const auto& v = layout->surface_polygons[i];
      surface_polygons[i].resize(2, static_cast<Eigen::Index>(v.size()));
      for (std::size_t k = 0; k < v.size(); ++k)
        surface_polygons[i].col(static_cast<Eigen::Index>(k)) = v[k];
    }
    dt = world.plant->dt();
    const double rate = std::clamp(config.state_rate_hz, 1e-3, 1.0 / dt);
    publish_every =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1.0 / (rate * dt))));
    restart();
  }

  // Back to the world's initial state (reset, scene load, start).
  void restart() {
    world.plant->reset();
    world.plant->measure(state);
    world.brain->reset(state);
    step = 0;
    in_contact.assign(layout->surface_names.size(), false);
    update_contacts(false);
    last_stance = world.brain->status().active_stance;
    last_held.clear();
    last_feasible = true;
    fell = false;
    fall_reason.clear();
    done_reported = false;
    // the fall reference: the terrain under the base (else the lowest link)
    const auto& b = state.base.position;
    if (auto g = scene::ground_pose(*world.scene, b.x(), b.y(), 0.0)) {
      ground_z = g->position.z();
    } else {
      ground_z = b.z();
      for (const scene::Pose& p : state.link_poses) ground_z = std::min(ground_z, p.position.z());
    }
    initial_height = std::max(state.base.position.z() - ground_z, 1e-3);
    dirty = true;
  }

  void emit(EventKind k, int stance = -1, std::string subject = {}, std::string message = {}) {
    Event e;
    e.step = step;
    e.sim_time = static_cast<double>(step) * dt;
    e.kind = k;
    e.stance = stance;
    e.subject = std::move(subject);
    e.message = std::move(message);
    self.events_.push(std::move(e));
    dirty = true;
  }

  // Contact made/broken per robot surface, from the plant's measured contacts.
  void update_contacts(bool report) {
    for (std::size_t i = 0; i < in_contact.size(); ++i) {
      const std::string& name = layout->surface_names[i];
      const ContactWrench* w = nullptr;
      for (const ContactWrench& c : state.contacts) {
        if (c.robot_surface == name) w = &c;
      }
      const bool now = w != nullptr;
      if (now != in_contact[i] && report) {
        emit(now ? EventKind::ContactMade : EventKind::ContactBroken, -1, name,
             now ? "on " + w->environment_surface : std::string());
      }
      in_contact[i] = now;
    }
  }

  void detect_events() {
    const BrainStatus& b = world.brain->status();
    update_contacts(true);
    if (b.active_stance != last_stance) {
      if (b.active_stance > last_stance) emit(EventKind::StanceReached, b.active_stance);
      last_stance = b.active_stance;
    }
    if (b.held_object != last_held) {
      if (!b.held_object.empty()) emit(EventKind::ObjectPicked, -1, b.held_object);
      if (!last_held.empty()) emit(EventKind::ObjectReleased, -1, last_held);
      last_held = b.held_object;
    }
    const bool feasible = !b.plan || b.plan->feasible;
    if (!feasible && last_feasible) emit(EventKind::PlanInfeasible, -1, {}, b.plan->status);
    last_feasible = feasible;
    if (!fell && state.base.position.z() - ground_z < config.fall_height_ratio * initial_height) {
      fell = true;
      fall_reason = "the base is below half its height";
      emit(EventKind::FallDetected, b.active_stance, {}, fall_reason);
    }
    for (const LinkTouch& t : state.link_touches) {
      if (fell || t.normal_force < config.touch_force) continue;
      fell = true;
      char force[32];
      std::snprintf(force, sizeof force, "%.0f N", t.normal_force);
      fall_reason = "unplanned contact: " + t.link + " pressed by " + t.touching + " with " +
                    force + " at t " + std::to_string(static_cast<double>(step) * dt) + " s";
      emit(EventKind::FallDetected, b.active_stance, {}, fall_reason);
    }
    if (b.completed && !done_reported) {
      done_reported = true;
      emit(EventKind::SequenceDone, b.active_stance);
    }
  }

  void write_lz_row() {
    const BrainStatus& b = world.brain->status();
    if (lz_csv == nullptr || !b.has_lz || !b.has_com_plan) return;
    int held = -1;
    if (!b.held_object.empty()) {
      for (std::size_t i = 0; i < world.scene->objects.size(); ++i)
        if (world.scene->objects[i].name == b.held_object) held = static_cast<int>(i);
    }
    std::fprintf(lz_csv, "%.3f,%.6g,%.6g,%d,%d\n", static_cast<double>(step) * dt,
                 b.lz_dot_wholebody, b.lz_dot_preview, b.active_stance, held);
  }

  void figures() {
    write_lz_row();
    const BrainStatus& b = world.brain->status();
    if (b.has_com_plan) {
      const Eigen::Vector3d& com = b.has_com_measured ? b.com_measured : state.com;
      com_err_sq += (com - b.com_plan).squaredNorm();
      ++com_samples;
    }
    static const Eigen::Matrix2Xd kNoPolygon;
    for (const ContactWrench& w : state.contacts) {
      const Eigen::Matrix2Xd* polygon = &kNoPolygon;
      double mu = 1.0;
      for (std::size_t i = 0; i < surface_polygons.size(); ++i) {
        if (layout->surface_names[i] != w.robot_surface) continue;
        polygon = &surface_polygons[i];
        if (i < layout->surface_friction.size()) mu = layout->surface_friction[i];
      }
      const int outside = outside_contact_cone(*world.scene, w, *polygon, mu);
      if (outside < 0) continue;
      ++contact_steps;
      cone_violations += outside;
    }
  }

  void publish() {
    std::shared_ptr<Snapshot> s = pool.acquire();  // recycled: the assignments below reuse storage
    s->step = step;
    s->sim_time = static_cast<double>(step) * dt;
    s->dt = dt;
    s->scene = world.scene;
    s->layout = layout;
    s->base = state.base;
    s->base_twist = state.base_twist;
    s->q = state.q;
    s->dq = state.dq;
    s->tau = state.tau;
    s->link_poses = state.link_poses;
    s->object_poses = state.object_poses;
    s->com = state.com;
    s->com_velocity = state.com_velocity;
    s->momentum = state.momentum;
    s->contacts = state.contacts;
    const BrainStatus& b = world.brain->status();
    s->phase = b.phase;
    s->active_stance = b.active_stance;
    s->stances_done = b.stances_done;
    s->held_object = b.held_object;
    s->paused = paused || (clock == ClockMode::Stepped && steps_remaining == 0);
    s->fallen = fell;
    s->done = b.completed;
    s->clock = clock;
    s->realtime_factor = realtime_factor;
    s->stances = world.brain->stances();
    s->plan = b.plan;
    self.snapshots_.publish(std::move(s));
    dirty = false;
  }

  void rebase() {
    rebase_time = Clock::now();
    rebase_tick = tick;
  }

  // One command between two steps: the loop's own commands here, the rest by the brain.
  Reply apply(const Command& c) {
    switch (c.kind) {
      case CommandKind::Pause:
        paused = true;
        steps_remaining = 0;
        emit(EventKind::Paused);
        return accept(c, step);
      case CommandKind::Resume:
        paused = false;
        steps_remaining = 0;
        rebase();
        emit(EventKind::Resumed);
        return accept(c, step);
      case CommandKind::Step:
        steps_remaining += c.steps;
        rebase();
        return accept(c, step, "stepping " + std::to_string(c.steps));
      case CommandKind::SetClock:
        clock = c.clock;
        rebase();
        dirty = true;
        return accept(c, step);
      case CommandKind::Reset: {
        const std::uint64_t at = step;
        restart();
        emit(EventKind::Reset);
        return accept(c, at);
      }
      case CommandKind::LoadScene: {
        World w;
        try {
          w = factory(c.scene);
        } catch (const std::exception& e) {
          return reject(c, ReplyCode::LoadFailed, "scene", e.what());
        }
        const std::uint64_t at = step;
        install(std::move(w));
        emit(EventKind::SceneLoaded, -1, world.scene->name);
        return accept(c, at);
      }
      default: {
        Reply r = world.brain->apply(c, step, state);
        if (r.accepted()) dirty = true;
        return r;
      }
    }
  }

  void apply_and_record(const Command& c, const std::function<void(const Reply&)>* reply) {
    const std::uint64_t at = tick;
    Reply r = apply(c);
    if (r.accepted() && journal) journal->record(at, c);
    if (reply != nullptr && *reply) (*reply)(r);
  }

  void take_commands() {
    while (!scheduled.empty() && scheduled.front().tick <= tick) {
      apply_and_record(scheduled.front().command, nullptr);
      scheduled.pop_front();
    }
    pending.clear();
    if (self.queue_.drain(pending) == 0) return;
    for (PendingCommand& p : pending) apply_and_record(p.command, &p.reply);
    pending.clear();
  }

  bool should_step() const {
    if (steps_remaining > 0) return true;
    return !paused && clock != ClockMode::Stepped;
  }

  void one_step() {
    world.brain->update(state, static_cast<double>(step) * dt, targets);
    world.plant->command(targets);
    world.plant->step();
    ++tick;
    ++step;
    world.plant->measure(state);
    figures();
    detect_events();
    if (steps_remaining > 0 && --steps_remaining == 0) {
      paused = true;
      emit(EventKind::Paused, -1, {}, "step done");
    }
    if (step % publish_every == 0 || dirty) publish();
  }

  std::optional<std::string> stop_reason() const {
    if (stop.load()) return "stop requested";
    if (config.end_tick && tick >= *config.end_tick) return "end tick reached";
    if (config.duration_s > 0.0 && static_cast<double>(tick) * dt >= config.duration_s - 0.5 * dt) {
      return "duration reached";
    }
    if (config.until_done) {
      const BrainStatus& b = world.brain->status();
      if (b.completed) return "sequence completed";
      if (b.failed) return "controller failed: " + b.failure;
      if (fell) return "fall detected";
    }
    return std::nullopt;
  }

  void update_rate() {
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - window_time).count();
    if (wall >= 1.0) {
      realtime_factor = static_cast<double>(tick - window_tick) * dt / wall;
      window_time = now;
      window_tick = tick;
    }
  }

  RunResult run() {
    const auto start = Clock::now();
    window_time = start;
    window_tick = tick;
    rebase();
    publish();
    std::optional<std::string> why;
    for (;;) {
      // commands first: one applied at the last tick (a replay's end tick) still counts
      take_commands();
      if ((why = stop_reason())) break;
      if (!should_step()) {
        if (dirty) publish();
        self.queue_.wait_until(Clock::now() + std::chrono::milliseconds(50));
        rebase();
        continue;
      }
      if (clock == ClockMode::Realtime && steps_remaining == 0) {
        const auto deadline =
            rebase_time + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                              static_cast<double>(tick - rebase_tick) * dt));
        const auto now = Clock::now();
        if (now < deadline) {
          if (self.queue_.wait_until(deadline)) continue;  // a command first, then the step
        } else if (now - deadline > std::chrono::milliseconds(100)) {
          rebase();  // too far behind: drop the lag instead of racing to catch up
        }
      }
      one_step();
      update_rate();
    }
    publish();

    RunResult r;
    const BrainStatus& b = world.brain->status();
    r.completed = b.completed;
    r.failed = b.failed;
    r.failure = b.failure;
    r.fell = fell;
    r.fall_reason = fall_reason;
    r.sim_time_s = static_cast<double>(step) * dt;
    r.ticks = tick;
    r.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    r.realtime_factor = r.wall_s > 0.0 ? static_cast<double>(tick) * dt / r.wall_s : 0.0;
    r.com_rms_m = com_samples > 0 ? std::sqrt(com_err_sq / static_cast<double>(com_samples)) : 0.0;
    r.friction_violation_ratio = contact_steps > 0 ? static_cast<double>(cone_violations) /
                                                         static_cast<double>(contact_steps)
                                                   : 0.0;
    r.timings = world.brain->timings();
    r.state_hash = state_hash(state);
    r.stop_reason = *why;
    if (journal) journal->finish(tick, r.state_hash);
    if (lz_csv != nullptr) std::fclose(lz_csv), lz_csv = nullptr;
    return r;
  }
};

Loop::Loop(LoopConfig config, WorldFactory factory, const std::filesystem::path& scene_file)
    : impl_(std::make_unique<Impl>(*this, std::move(config), std::move(factory), scene_file)) {}

Loop::~Loop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
  queue_.close();
}

void Loop::schedule(std::vector<JournalEntry> entries) {
  for (JournalEntry& e : entries) {
    if (affects_trajectory(e.command.kind)) impl_->scheduled.push_back(std::move(e));
  }
}

RunResult Loop::run() {
  result_ = impl_->run();
  queue_.close();
  snapshots_.close();
  finished_ = true;
  return result_;
}

void Loop::start() {
  thread_ = std::thread([this] { run(); });
}

void Loop::request_stop() {
  impl_->stop = true;
  queue_.wake();
}

RunResult Loop::wait() {
  if (thread_.joinable()) thread_.join();
  return result_;
}

}  // namespace corniche::core
