// corniche-preview: the open-loop preview plan of a scene, for offline study.
//
// Loads the robot description and the scene, times the stance sequence (eq. 17), then runs the
// preview controller in receding horizon over the whole sequence, each replan starting from the
// previous plan (perfect tracking). Prints, every --dt seconds: CoM, momentum, per-contact
// wrenches, L̇z (uncontrolled, a posteriori) and mass; then the stance timings and solve times.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/model/robot_description.hpp"
#include "control/preview/controller.hpp"
#include "control/scene/parse.hpp"
#include "control/stance/from_robot.hpp"

namespace {

using namespace corniche;
using nlohmann::json;

json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

struct Row {
  preview::PlanPoint point;
  std::vector<std::pair<std::string, preview::Vector6d>> wrenches;  // world (f, l) at contact
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

const char* kind_name(const stance::Transition& t) {
  if (t.kind == stance::TransitionKind::Support) return "support";
  return t.move == stance::MoveKind::Make ? "move_make" : "move_release";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"corniche-preview: multi-contact model preview plan of a scene (open loop)"};
  std::string robot_file, scene_file;
  bool as_json = false, as_csv = false;
  double dt = 0.05, extra = 1.0;
  std::vector<double> axis;
  preview::Settings settings;
  app.add_option("--robot", robot_file, "robot description YAML (default: the scene's robot)");
  app.add_option("--scene", scene_file, "scene YAML")->required();
  auto* j = app.add_flag("--json", as_json, "print JSON");
  app.add_flag("--csv", as_csv, "print CSV (one row per output time)")->excludes(j);
  app.add_option("--dt", dt, "output period, s")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--samples", settings.samples, "preview samples K")
      ->check(CLI::Range(2, 200))
      ->capture_default_str();
  app.add_option("--horizon", settings.horizon, "preview window, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--replan-period", settings.replan_period, "receding-horizon period, s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--after", extra, "plan this long after the last stance, s")
      ->capture_default_str();
  app.add_option("--yaw-weight", settings.weights.yaw_rate,
                 "weight on the linearised L̇z (0: uncontrolled, as in the paper)")
      ->capture_default_str();
  app.add_option("--axis", axis, "preferred axis w3 (3 numbers, default: against gravity)")
      ->expected(3);
  CLI11_PARSE(app, argc, argv);

  scene::Scene scene;
  stance::RobotSetup setup;
  stance::StanceSequence seq;
  preview::Schedule schedule;
  try {
    scene = scene::load_scene(scene_file);
    if (robot_file.empty()) robot_file = scene.robot.description_file.string();
    const model::RobotDescription robot = model::loadRobotDescription(robot_file);
    std::vector<std::string> names;
    for (const auto& c : robot.contacts) names.push_back(c.name);
    scene::check_robot_surfaces(scene, names);
    setup = stance::robot_setup(robot, scene);
    seq = stance::build_sequence(stance::stances_from_scene(scene, setup.surfaces),
                                 stance::sequence_options(setup));
    preview::ScheduleOptions so;
    if (axis.size() == 3) so.preferred_axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
    schedule = preview::make_schedule(seq, setup.mass, scene.gravity,
                                      stance::pickups_from_sequence(seq, scene), so);
  } catch (const std::exception& e) {
    std::cerr << "corniche-preview: " << e.what() << "\n";
    return 2;
  }
  int max_contacts = 1;
  for (const auto& ph : schedule.phases)
    max_contacts = std::max<int>(max_contacts, static_cast<int>(ph.contacts.size()));
  for (const auto& c : schedule.contacts)
    settings.max_edges = std::max(settings.max_edges, c.num_edges);
  settings.max_contacts = max_contacts;

  preview::PreviewController controller(settings);
  preview::PreviewPlan plan = controller.make_plan();
  preview::MeasuredState state;
  state.com = setup.initial_com;
  std::vector<Row> rows;
  std::vector<double> build_ms, solve_ms;
  json failures = json::array();
  const double t_end = seq.end_time() + extra;
  double next_output = 0.0;
  for (double t = 0.0; t < t_end - 1e-9; t += settings.replan_period) {
    const preview::ReplanResult r = controller.replan(schedule, t, state, plan);
    build_ms.push_back(r.build_ms);
    solve_ms.push_back(r.solve_ms);
    if (!r.ok()) {
      failures.push_back(
          {{"t", t}, {"status", preview::to_string(r.status)}, {"reason", r.reason}});
      if (!plan.valid) break;  // nothing to follow
    }
    const double until = std::min(t + settings.replan_period, t_end);
    for (; next_output < until - 1e-9; next_output += dt) {
      Row row;
      row.point = plan.sample(next_output);
      const int k = plan.sample_index(next_output);
      for (int s = 0; s < plan.contact_count[k]; ++s)
        row.wrenches.emplace_back(
            schedule.contacts[plan.contact_ids[k * plan.max_contacts + s]].name,
            plan.wrench_world[k * plan.max_contacts + s]);
      rows.push_back(std::move(row));
    }
    const preview::PlanPoint q = plan.sample(until);
    state.com = q.com, state.com_velocity = q.com_velocity,
    state.angular_momentum = q.angular_momentum;
  }

  if (as_json) {
    json out;
    out["scene"] = scene.name;
    out["robot"] = robot_file;
    out["mass"] = setup.mass;
    out["samples"] = settings.samples;
    out["horizon"] = settings.horizon;
    out["stance_times"] = seq.times;
    json tr = json::array();
    for (const auto& t : seq.transitions)
      tr.push_back({{"kind", kind_name(t)},
                    {"from", t.from},
                    {"start", t.start},
                    {"end", t.end},
                    {"distance", t.distance}});
    out["transitions"] = tr;
    json pts = json::array();
    for (const Row& r : rows) {
      const auto& p = r.point;
      json w = json::array();
      for (const auto& [name, wr] : r.wrenches)
        w.push_back(
            {{"contact", name}, {"force", vec(wr.head<3>())}, {"moment", vec(wr.tail<3>())}});
      pts.push_back({{"t", p.t},
                     {"mass", p.mass},
                     {"com", vec(p.com)},
                     {"com_velocity", vec(p.com_velocity)},
                     {"com_acceleration", vec(p.com_acceleration)},
                     {"angular_momentum", vec(p.angular_momentum)},
                     {"angular_momentum_rate", vec(p.angular_momentum_rate)},
                     {"lz_dot", p.lz_dot},
                     {"wrenches", w}});
    }
    out["plan"] = pts;
    out["replans"] = {
        {"count", build_ms.size()},
        {"build_ms_median", median(build_ms)},
        {"solve_ms_median", median(solve_ms)},
        {"solve_ms_max",
         solve_ms.empty() ? 0.0 : *std::max_element(solve_ms.begin(), solve_ms.end())},
        {"failures", failures}};
    std::cout << out.dump(2) << "\n";
  } else if (as_csv) {
    std::printf("t,mass,com_x,com_y,com_z,vel_x,vel_y,vel_z,L_x,L_y,L_z,lz_dot");
    for (int s = 0; s < max_contacts; ++s)
      std::printf(",c%d_name,c%d_fx,c%d_fy,c%d_fz,c%d_lx,c%d_ly,c%d_lz", s, s, s, s, s, s, s);
    std::printf("\n");
    for (const Row& r : rows) {
      const auto& p = r.point;
      std::printf("%.4f,%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", p.t, p.mass,
                  p.com.x(), p.com.y(), p.com.z(), p.com_velocity.x(), p.com_velocity.y(),
                  p.com_velocity.z(), p.angular_momentum.x(), p.angular_momentum.y(),
                  p.angular_momentum.z(), p.lz_dot);
      for (int s = 0; s < max_contacts; ++s) {
        if (s < static_cast<int>(r.wrenches.size())) {
          const auto& w = r.wrenches[s].second;
          std::printf(",%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", r.wrenches[s].first.c_str(), w(0), w(1),
                      w(2), w(3), w(4), w(5));
        } else {
          std::printf(",,,,,,,");
        }
      }
      std::printf("\n");
    }
  } else {
    std::printf("scene %s, robot %s, mass %.2f kg, %zu stances\n", scene.name.c_str(),
                robot_file.c_str(), setup.mass, seq.stances.size());
    std::printf("transitions (eq. 17):\n");
    for (const auto& t : seq.transitions)
      std::printf("  %2d -> %2d  %-12s  d/l = %.3f m  [%.3f, %.3f] s\n", t.from, t.from + 1,
                  kind_name(t), t.distance, t.start, t.end);
    std::printf("%7s %7s %8s %8s %8s %8s %8s %8s %8s %8s  wrenches (fz per contact, N)\n", "t",
                "mass", "com_x", "com_y", "com_z", "L_x", "L_y", "L_z", "Lz_dot", "vel_x");
    for (const Row& r : rows) {
      const auto& p = r.point;
      std::printf("%7.3f %7.2f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f %8.4f ", p.t, p.mass,
                  p.com.x(), p.com.y(), p.com.z(), p.angular_momentum.x(), p.angular_momentum.y(),
                  p.angular_momentum.z(), p.lz_dot, p.com_velocity.x());
      for (const auto& [name, w] : r.wrenches) std::printf(" %s=%.1f", name.c_str(), w(2));
      std::printf("\n");
    }
    std::printf("replans: %zu, build median %.3f ms, solve median %.3f ms, failures %zu\n",
                build_ms.size(), median(build_ms), median(solve_ms), failures.size());
    for (const auto& f : failures)
      std::printf("  t = %.3f: %s: %s\n", f["t"].get<double>(),
                  f["status"].get<std::string>().c_str(), f["reason"].get<std::string>().c_str());
  }
  return failures.empty() ? 0 : 1;
}
