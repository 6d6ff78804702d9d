#include "control/stance/from_scene.hpp"

#include <algorithm>

namespace corniche::stance {

std::vector<Stance> stances_from_scene(const scene::Scene& scene,
                                       const std::vector<RobotSurface>& surfaces) {
  std::vector<Stance> out;
  out.reserve(scene.stances.size());
  for (std::size_t s = 0; s < scene.stances.size(); ++s) {
    const scene::Stance& in = scene.stances[s];
    const std::string where =
        (in.key.empty() ? "stances[" + std::to_string(s) + "]" : in.key) + ": ";
    Stance st;
    st.label = in.label;
    st.duration = in.duration;
    if (in.com) st.com = *in.com, st.com_given = true;
    for (const scene::Contact& c : in.contacts) {
      const auto it = std::find_if(surfaces.begin(), surfaces.end(), [&](const RobotSurface& r) {
        return r.name == c.robot_surface;
      });
      if (it == surfaces.end())
        throw SequenceError(where + "unknown robot surface '" + c.robot_surface + "'");
      Contact k;
      k.robot_surface = c.robot_surface;
      k.link = it->link;
      k.environment_surface = c.environment_surface;
      k.pose = c.pose.isometry();
      k.polygon = it->polygon;
      double env_friction = it->friction;
      if (const scene::Terrain* t = scene.find_terrain(c.environment_surface)) {
        env_friction = t->friction;
      } else if (const scene::Object* o = scene.find_object(c.environment_surface)) {
        env_friction = o->friction;
        k.on_object = o->pickable;
      } else {
        throw SequenceError(where + "unknown environment surface '" + c.environment_surface + "'");
      }
      k.friction = c.friction ? *c.friction : std::min(it->friction, env_friction);
      st.contacts.push_back(std::move(k));
    }
    out.push_back(std::move(st));
  }
  return out;
}

std::vector<Pickup> pickups_from_sequence(const StanceSequence& seq, const scene::Scene& scene) {
  std::vector<Pickup> out;
  for (std::size_t s = 0; s < seq.stances.size(); ++s) {
    for (const Contact& c : seq.stances[s].contacts) {
      if (!c.on_object) continue;
      const bool known = std::any_of(out.begin(), out.end(), [&](const Pickup& p) {
        return p.object == c.environment_surface;
      });
      if (known) continue;
      const scene::Object* o = scene.find_object(c.environment_surface);
      if (o == nullptr) continue;
      out.push_back({o->name, seq.times[s], o->mass, o->pose.position});
    }
  }
  return out;
}

}  // namespace corniche::stance
