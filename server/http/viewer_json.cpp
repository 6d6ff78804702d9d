#include "server/http/viewer_json.hpp"

#include <algorithm>

#include "server/core/command_json.hpp"

namespace corniche::http {
namespace {

using nlohmann::json;

json v3(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

template <class T>
json opt(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

const char* status_name(core::StanceStatus s) {
  switch (s) {
    case core::StanceStatus::Done:
      return "done";
    case core::StanceStatus::Active:
      return "active";
    case core::StanceStatus::Future:
      return "future";
  }
  return "future";
}

}  // namespace

json state_to_json(const core::Snapshot& s, const StateExtras& extras) {
  json contacts = json::array();
  for (const auto& c : s.contacts)
    contacts.push_back(
        {{"robot_surface", c.robot_surface},
         {"environment_surface", c.environment_surface},
         {"force", v3(c.force)},
         {"normal_force", c.force.dot(c.pose.orientation * Eigen::Vector3d::UnitZ())}});
  json momentum = json::array();
  for (int i = 0; i < 6; ++i) momentum.push_back(s.momentum[i]);
  return json{
      {"type", "state"},
      {"step", s.step},
      {"sim_time", s.sim_time},
      {"scene", s.scene ? s.scene->name : std::string()},
      {"paused", s.paused},
      {"clock", core::to_string(s.clock)},
      {"realtime_factor", s.realtime_factor},
      {"phase", s.phase},
      {"active_stance", s.active_stance},
      {"stances_done", s.stances_done},
      {"held_object", s.held_object},
      {"objects", s.layout ? s.layout->object_names : std::vector<std::string>{}},
      {"fallen", s.fallen},
      {"done", s.done},
      {"base", core::to_json(s.base)},
      {"com", v3(s.com)},
      {"com_velocity", v3(s.com_velocity)},
      {"com_plan", extras.com_plan ? v3(*extras.com_plan) : json(nullptr)},
      {"momentum", momentum},
      {"ldot_z",
       {{"wholebody", opt(extras.ldot_z_wholebody)}, {"preview", opt(extras.ldot_z_preview)}}},
      {"contacts", contacts}};
}

json plan_to_json(const core::PlanView& plan) {
  json t = json::array(), com = json::array(), lz = json::array(), ldot = json::array();
  const auto& p = plan.samples;
  for (std::size_t i = 0; i < p.size(); ++i) {
    t.push_back(p[i].time);
    com.push_back(v3(p[i].com));
    lz.push_back(p[i].angular_momentum.z());
    // Central differences inside, one-sided at the ends.
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, p.size() - 1);
    const double dt = p[b].time - p[a].time;
    ldot.push_back(dt > 0 ? (p[b].angular_momentum.z() - p[a].angular_momentum.z()) / dt : 0.0);
  }
  return json{{"type", "plan"},
              {"step", plan.step},
              {"sim_time", plan.sim_time},
              {"feasible", plan.feasible},
              {"status", plan.status},
              {"solve_ms", plan.solve_ms},
              {"t", t},
              {"com", com},
              {"l_z", lz},
              {"ldot_z", ldot}};
}

json stances_to_json(const core::StanceSequenceView& seq) {
  json stances = json::array();
  for (std::size_t i = 0; i < seq.stances.size(); ++i) {
    json j = core::to_json(seq.stances[i]);
    j["index"] = i;
    j["status"] = i < seq.status.size() ? status_name(seq.status[i]) : "future";
    stances.push_back(std::move(j));
  }
  return json{{"type", "stances"},
              {"revision", seq.revision},
              {"active", seq.active},
              {"done", seq.done},
              {"stances", stances}};
}

json event_to_json(const core::Event& e) {
  return json{{"type", "event"},
              {"seq", e.seq},
              {"step", e.step},
              {"sim_time", e.sim_time},
              {"kind", core::to_string(e.kind)},
              {"stance", e.stance},
              {"subject", e.subject},
              {"message", e.message}};
}

void plan_at(const core::PlanView& plan, double t, StateExtras& out) {
  const auto& p = plan.samples;
  if (p.size() < 2 || t < p.front().time || t > p.back().time) return;
  const auto it = std::upper_bound(p.begin(), p.end(), t,
                                   [](double v, const core::PlanSample& s) { return v < s.time; });
  const std::size_t b =
      std::min<std::size_t>(std::max<std::ptrdiff_t>(it - p.begin(), 1), p.size() - 1);
  const std::size_t a = b - 1;
  const double dt = p[b].time - p[a].time;
  if (!(dt > 0)) return;
  const double w = (t - p[a].time) / dt;
  out.com_plan = (1 - w) * p[a].com + w * p[b].com;
  out.ldot_z_preview = (p[b].angular_momentum.z() - p[a].angular_momentum.z()) / dt;
}

}  // namespace corniche::http
