#include "control/scene/walk.hpp"

#include <cmath>

#include "control/scene/geometry.hpp"
#include "control/scene/yaml_reader.hpp"

namespace corniche::scene::detail {
namespace {

struct Foot {
  std::string robot_surface;
  double lateral;  // +: left of the walking direction
};

bool same_pose(const Pose& a, const Pose& b) {
  return (a.position - b.position).norm() < 1e-9 &&
         a.orientation.angularDistance(b.orientation) < 1e-9;
}

bool same_stance(const Stance& a, const Stance& b) {
  if (a.contacts.size() != b.contacts.size()) return false;
  for (const Contact& ca : a.contacts) {
    bool found = false;
    for (const Contact& cb : b.contacts)
      found = found ||
              (ca.robot_surface == cb.robot_surface &&
               ca.environment_surface == cb.environment_surface && same_pose(ca.pose, cb.pose));
    if (!found) return false;
  }
  return true;
}

}  // namespace

void expand_walk(const YAML::Node& node, const std::string& file, const std::string& key,
                 Scene& scene) {
  MapReader m(node, file, key);
  const Eigen::Vector2d from = m.numbers("from", 2);
  const Eigen::Vector2d to = m.numbers("to", 2);
  const double step_length = m.number("step_length");
  if (!(step_length > 0.0)) fail(file, m.path("step_length"), "must be > 0");
  const double step_width = m.number("step_width");
  if (!(step_width > 0.0)) fail(file, m.path("step_width"), "must be > 0");
  const std::string first = m.text_or("first", "right");
  if (first != "left" && first != "right")
    fail(file, m.path("first"), "expected left or right, got '" + first + "'");
  const std::string surface = m.text_or("surface", "auto");
  const Foot left{m.text_or("left", "left_foot"), 0.5 * step_width};
  const Foot right{m.text_or("right", "right_foot"), -0.5 * step_width};
  const double com_height = m.number_or("com_height", 0.0);
  if (com_height < 0.0) fail(file, m.path("com_height"), "must be >= 0");
  std::optional<double> duration;
  if (m.has("duration")) {
    duration = m.number("duration");
    if (!(*duration > 0.0)) fail(file, m.path("duration"), "must be > 0");
  }
  m.finish();

  const Eigen::Vector2d delta = to - from;
  const double distance = delta.norm();
  if (distance < 1e-9) fail(file, m.path("to"), "walk goal equals its start");
  if (surface != "auto" && scene.find_terrain(surface) == nullptr)
    fail(file, m.path("surface"), "no terrain named '" + surface + "'");
  const Eigen::Vector2d dir = delta / distance;
  const Eigen::Vector2d side(-dir.y(), dir.x());
  const double yaw = std::atan2(dir.y(), dir.x());
  const int steps = static_cast<int>(std::ceil(distance / step_length - 1e-9));
  const double advance = distance / steps;

  auto place = [&](const Foot& f, double along, const std::string& at) {
    const Eigen::Vector2d xy = from + along * dir + f.lateral * side;
    std::optional<Pose> pose;
    std::string env = surface;
    if (surface == "auto") {
      for (const Terrain& t : scene.terrain) {
        const auto p = top_surface_pose(t, xy.x(), xy.y(), yaw);
        if (p && (!pose || p->position.z() > pose->position.z() + 1e-9)) {
          pose = p;
          env = t.name;
        }
      }
    } else {
      pose = top_surface_pose(*scene.find_terrain(surface), xy.x(), xy.y(), yaw);
    }
    if (!pose)
      fail(file, at,
           "footstep of " + f.robot_surface + " at (" + std::to_string(xy.x()) + ", " +
               std::to_string(xy.y()) + ") is above no terrain top surface");
    return Contact{f.robot_surface, env, *pose, std::nullopt};
  };

  int generated = 0;
  auto emit = [&](std::vector<Contact> contacts) {
    Stance s;
    s.key = key + "#" + std::to_string(generated);
    s.label = "walk " + std::to_string(generated);
    s.contacts = std::move(contacts);
    if (com_height > 0.0) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const Contact& k : s.contacts) c += k.pose.position;
      c /= static_cast<double>(s.contacts.size());
      c.z() += com_height;
      s.com = c;
    }
    if (duration) s.duration = duration;
    ++generated;
    scene.stances.push_back(std::move(s));
  };

  // Alternate feet: the swing foot goes from `along` of the previous step to `along + advance`
  // ahead of the support foot; the last step brings the trailing foot beside the leading one.
  const Foot* swing = first == "right" ? &right : &left;
  const Foot* support = first == "right" ? &left : &right;
  Contact c_swing = place(*swing, 0.0, m.path("from"));
  Contact c_support = place(*support, 0.0, m.path("from"));
  Stance start;
  start.contacts = {c_swing, c_support};
  if (scene.stances.empty() || !same_stance(scene.stances.back(), start))
    emit({c_swing, c_support});
  for (int k = 1; k <= steps + 1; ++k) {
    const double along = std::min(k, steps) * advance;
    emit({c_support});
    c_swing = place(*swing, along, key + " step " + std::to_string(k));
    emit({c_swing, c_support});
    std::swap(swing, support);
    std::swap(c_swing, c_support);
  }
}

}  // namespace corniche::scene::detail
