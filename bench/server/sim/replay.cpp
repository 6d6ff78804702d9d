// The physics step alone on the closed loop's own trajectories: `record` runs a scene in closed
// loop (Bullet world + the whole-body Controller, default settings: cl::run's loop of
// tests/closed_loop/run_scene.hpp)
// and saves every step's joint commands; `play` replays them open loop into a fresh World, so
// that the step's cost (and its instruction count under callgrind) is measured on the states
// the scenes really visit, without the controller's. With the same physics the replay is the
// recorded run bit for bit (its final state hash is printed by both), which is how a change of
// the step's structure is checked not to change what is simulated.
//   sim_replay record SCENE FILE [SECONDS]
//   sim_replay play SCENE FILE [--reps R] [--steps N] [--stock] [--per-second] [--touches]
//                   [--opt NAME=VALUE ...]
// SCENE is a scene file or a name under assets/scenes. --opt sets a WorldOptions field by name
// (see options() below). play prints the median CPU µs per step over R replays and the mean
// contact manifolds, points, solver iterations and contact solves per step.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "control/model/robot_description.hpp"
#include "control/scene/parse.hpp"
#include "control/wholebody/controller.hpp"
#include "server/sim/world.hpp"
#include "tests/closed_loop/run_scene.hpp"  // the closed loop of the acceptance tests

namespace {

using namespace corniche;

std::filesystem::path scene_path(const std::string& s) {
  if (s.find('/') == std::string::npos && s.find('.') == std::string::npos)
    return std::filesystem::path(CORNICHE_SOURCE_DIR) / "assets/scenes" / (s + ".yaml");
  return s;
}

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// FNV-1a over the bytes of q, v and the object poses.
std::uint64_t state_hash(const sim::World& w) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const double* p, std::size_t n) {
    const auto* b = reinterpret_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n * sizeof(double); ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  mix(w.q().data(), static_cast<std::size_t>(w.q().size()));
  mix(w.v().data(), static_cast<std::size_t>(w.v().size()));
  for (const auto& o : w.objects()) mix(o.pose.data(), 16);
  return h;
}

struct Recording {
  int nj = 0;
  std::vector<double> commands;  // steps x (q_target, v_target, tau), nj each
  long steps() const { return nj > 0 ? static_cast<long>(commands.size()) / (3 * nj) : 0; }
};

void apply(sim::World& w, const Recording& rec, long k, Eigen::VectorXd& a, Eigen::VectorXd& b,
           Eigen::VectorXd& c) {
  const double* p = &rec.commands[static_cast<std::size_t>(k * 3 * rec.nj)];
  a = Eigen::Map<const Eigen::VectorXd>(p, rec.nj);
  b = Eigen::Map<const Eigen::VectorXd>(p + rec.nj, rec.nj);
  c = Eigen::Map<const Eigen::VectorXd>(p + 2 * rec.nj, rec.nj);
  w.set_position_targets(a, b);
  w.set_feedforward(c);
}

int record(const std::string& scene_arg, const std::string& file, double seconds) {
  const scene::Scene scene = scene::load_scene(scene_path(scene_arg));
  const model::RobotDescription robot = model::loadRobotDescription(scene.robot.description_file);
  sim::World world(robot, scene);
  wholebody::Controller c(robot.model, robot, scene, wholebody::ControllerConfig{});
  auto m = wholebody::MeasuredState::zeros(robot.model, robot, scene);
  closed_loop::measure(world, robot, m);
  c.reset(m);
  Recording rec;
  rec.nj = robot.model.nj;
  while (world.time() < seconds) {  // cl::run's loop, recording what it sends
    closed_loop::measure(world, robot, m);
    const auto& cmd = closed_loop::control_step(world, c, m);
    for (const Eigen::VectorXd* v : {&cmd.q_target, &cmd.v_target, &cmd.tau})
      rec.commands.insert(rec.commands.end(), v->data(), v->data() + v->size());
    const auto s = c.snapshot().status;
    if (s == wholebody::Status::Completed || s == wholebody::Status::Failed) break;
  }
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(&rec.nj), sizeof rec.nj);
  out.write(reinterpret_cast<const char*>(rec.commands.data()),
            static_cast<std::streamsize>(rec.commands.size() * sizeof(double)));
  std::printf("recorded %ld steps (%.3f s, %s%s), state hash %016llx\n", rec.steps(), world.time(),
              wholebody::to_string(c.snapshot().status),
              c.snapshot().failure.empty() ? "" : (": " + c.snapshot().failure).c_str(),
              static_cast<unsigned long long>(state_hash(world)));
  return 0;
}

Recording load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file + ": cannot read");
  Recording rec;
  in.read(reinterpret_cast<char*>(&rec.nj), sizeof rec.nj);
  in.seekg(0, std::ios::end);
  const auto bytes = static_cast<std::size_t>(in.tellg()) - sizeof rec.nj;
  in.seekg(sizeof rec.nj);
  rec.commands.resize(bytes / sizeof(double));
  in.read(reinterpret_cast<char*>(rec.commands.data()), static_cast<std::streamsize>(bytes));
  return rec;
}

bool set_option(sim::WorldOptions& o, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string k = kv.substr(0, eq);
  const double v = std::atof(kv.c_str() + eq + 1);
  if (k == "solver_iterations")
    o.solver_iterations = static_cast<int>(v);
  else if (k == "solver_residual")
    o.solver_residual = v;
  else if (k == "warm_start")
    o.warm_start = v;
  else if (k == "shared_contact_basis")
    o.shared_contact_basis = v != 0;
  else if (k == "skip_far_plane_pairs")
    o.skip_far_plane_pairs = v != 0;
  else if (k == "skip_link_prediction")
    o.skip_link_prediction = v != 0;
  else if (k == "link_space_iterations")
    o.link_space_iterations = v != 0;
  else if (k == "limit_rows")
    o.limit_rows = v != 0;
  else
    return false;
  return true;
}

int play(const std::string& scene_arg, const std::string& file, int argc, char** argv) {
  int reps = 1;
  long max_steps = -1;
  bool per_second = false, touches = false;
  sim::WorldOptions o;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc)
      reps = std::atoi(argv[++i]);
    else if (a == "--steps" && i + 1 < argc)
      max_steps = std::atol(argv[++i]);
    else if (a == "--touches")
      touches = true;
    else if (a == "--per-second")
      per_second = true;
    else if (a == "--stock")
      o.shared_contact_basis = o.skip_far_plane_pairs = o.limit_rows = false;
    else if (a == "--opt" && i + 1 < argc && set_option(o, argv[i + 1]))
      ++i;
    else
      throw std::runtime_error("unknown argument " + a);
  }
  const scene::Scene scene = scene::load_scene(scene_path(scene_arg));
  const model::RobotDescription robot = model::loadRobotDescription(scene.robot.description_file);
  const Recording rec = load(file);
  if (rec.nj != robot.model.nj) throw std::runtime_error(file + ": not this robot's commands");
  const long n = max_steps >= 0 ? std::min(max_steps, rec.steps()) : rec.steps();
  Eigen::VectorXd a(rec.nj), b(rec.nj), c(rec.nj);
  std::vector<double> us;
  double manifolds = 0, points = 0, iterations = 0, solves = 0, link_space = 0;
  double window_t0 = 0, window_points = 0, window_iterations = 0;
  std::vector<sim::LinkTouch> step_touches;
  struct Worst {
    int body;
    std::string touching;
    double force, t_max, t_first_20, t_last_20;
    long steps_20;
  };
  std::vector<Worst> worst;  // links without a contact surface: largest touch, first >= 20 N
  std::uint64_t hash = 0;
  for (int r = 0; r < reps; ++r) {
    sim::World w(robot, scene, o);
    const double t0 = cpu_s();
    window_t0 = t0;
    for (long k = 0; k < n; ++k) {
      apply(w, rec, k, a, b, c);
      w.step();
      if (r == 0) {
        const sim::StepStats st = w.last_step_stats();
        manifolds += st.manifolds;
        points += st.contact_points;
        iterations += st.solver_iterations;
        solves += st.contact_solves;
        link_space += st.link_space;
        if (touches) {
          w.link_touches(step_touches);
          for (const sim::LinkTouch& t : step_touches) {
            if (t.surface >= 0) continue;
            auto it = std::find_if(worst.begin(), worst.end(), [&](const Worst& x) {
              return x.body == t.body && x.touching == t.touching;
            });
            if (it == worst.end())
              it = worst.insert(worst.end(), {t.body, t.touching, 0, 0, -1, -1, 0});
            if (t.normal_force > it->force) it->force = t.normal_force, it->t_max = w.time();
            if (t.normal_force >= 20.0) {
              if (it->t_first_20 < 0) it->t_first_20 = w.time();
              it->t_last_20 = w.time();
              ++it->steps_20;
            }
          }
        }
        window_points += st.contact_points;
        window_iterations += st.solver_iterations;
        if (per_second && (k + 1) % 1000 == 0) {
          const double t = cpu_s();
          std::printf("  t %5.1f s: %6.1f us/step, %5.1f points, %5.2f iterations\n", w.time(),
                      1e3 * (t - window_t0), 1e-3 * window_points, 1e-3 * window_iterations);
          window_t0 = t;
          window_points = window_iterations = 0;
        }
      }
    }
    us.push_back(1e6 * (cpu_s() - t0) / static_cast<double>(std::max(1L, n)));
    if (r == 0) hash = state_hash(w);
  }
  for (const Worst& x : worst)
    std::printf(
        "touch: %s on %s, max %.1f N at %.3f s; >= 20 N in %ld steps, from %.3f to %.3f s\n",
        robot.model.bodies[static_cast<std::size_t>(x.body)].name.c_str(), x.touching.c_str(),
        x.force, x.t_max, x.steps_20, x.t_first_20, x.t_last_20);
  std::sort(us.begin(), us.end());
  const double dn = static_cast<double>(std::max(1L, n));
  std::printf(
      "played %ld steps: median %.1f us/step over %d (min %.1f max %.1f), state hash %016llx; "
      "per step: %.1f manifolds, %.1f points, %.2f iterations, %.1f contact solves, link space "
      "%.1f\n",
      n, us[us.size() / 2], reps, us.front(), us.back(), static_cast<unsigned long long>(hash),
      manifolds / dn, points / dn, iterations / dn, solves / dn, link_space / dn);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc >= 4 && std::strcmp(argv[1], "record") == 0)
      return record(argv[2], argv[3], argc > 4 ? std::atof(argv[4]) : 1e9);
    if (argc >= 4 && std::strcmp(argv[1], "play") == 0)
      return play(argv[2], argv[3], argc - 4, argv + 4);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_replay: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr,
               "usage: %s record SCENE FILE [SECONDS] | play SCENE FILE [--reps R] [--steps N] "
               "[--stock] [--opt NAME=VALUE]\n",
               argv[0]);
  return 2;
}
