#include "server/dds/convert.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace corniche::dds {

namespace {

// The IDL's C types use char* for strings; Cyclone only reads them when writing.
char* cstr(const std::string& s) {
  return const_cast<char*>(s.c_str());
}

std::string copy(const char* s) {
  return s != nullptr ? std::string(s) : std::string();
}

void to_idl(const scene::Pose& p, corniche_msg_Pose& out) {
  for (int i = 0; i < 3; ++i) out.position[i] = p.position[i];
  const auto& q = p.orientation.coeffs();  // Eigen stores x y z w
  for (int i = 0; i < 4; ++i) out.orientation[i] = q[i];
}

scene::Pose from_idl(const corniche_msg_Pose& p) {
  scene::Pose out;
  out.position = Eigen::Vector3d(p.position[0], p.position[1], p.position[2]);
  out.orientation =
      Eigen::Quaterniond(p.orientation[3], p.orientation[0], p.orientation[1], p.orientation[2]);
  return out;
}

template <typename Seq, typename T>
void point(Seq& seq, T* data, std::size_t n) {
  seq._maximum = static_cast<uint32_t>(n);
  seq._length = static_cast<uint32_t>(n);
  seq._buffer = n > 0 ? data : nullptr;
  seq._release = false;
}

corniche_msg_StanceStatus to_idl(core::StanceStatus s) {
  switch (s) {
    case core::StanceStatus::Done:
      return corniche_msg_STANCE_DONE;
    case core::StanceStatus::Active:
      return corniche_msg_STANCE_ACTIVE;
    case core::StanceStatus::Future:
      return corniche_msg_STANCE_FUTURE;
  }
  return corniche_msg_STANCE_FUTURE;
}

}  // namespace

scene::Stance from_idl(const corniche_msg_Stance& s) {
  scene::Stance out;
  out.label = copy(s.label);
  for (uint32_t i = 0; i < s.contacts._length; ++i) {
    const corniche_msg_Contact& k = s.contacts._buffer[i];
    scene::Contact c;
    c.robot_surface = copy(k.robot_surface);
    c.environment_surface = copy(k.environment_surface);
    c.pose = from_idl(k.pose);
    if (!(k.friction < 0.0)) c.friction = k.friction;  // NaN is kept, for validation to refuse
    out.contacts.push_back(std::move(c));
  }
  if (s.has_com) out.com = Eigen::Vector3d(s.com[0], s.com[1], s.com[2]);
  if (!(s.duration < 0.0)) out.duration = s.duration;
  return out;
}

core::Command from_idl(const corniche_msg_Command& c) {
  core::Command out;
  out.id = c.id;
  out.client = copy(c.client);
  out.kind = static_cast<core::CommandKind>(c.kind);  // range-checked by validate_fields
  out.stance_index = c.stance_index;
  out.stance_label = copy(c.stance_label);
  out.stance = from_idl(c.stance_value);
  out.robot_surface = copy(c.robot_surface);
  out.environment_surface = copy(c.environment_surface);
  out.pose = from_idl(c.pose);
  out.duration = c.duration;
  out.object = copy(c.object);
  out.steps = c.steps;
  out.scene = copy(c.scene);
  out.clock = static_cast<core::ClockMode>(c.clock);
  return out;
}

void to_idl(const core::Snapshot& s, const std::string& instance, StateBuffers& buf,
            corniche_msg_RobotState& out) {
  std::memset(&out, 0, sizeof out);
  out.instance = cstr(instance);
  out.step = s.step;
  out.sim_time = s.sim_time;
  to_idl(s.base, out.base);
  for (int i = 0; i < 6; ++i) out.base_twist[i] = s.base_twist[i];
  const auto& names = s.layout->joint_names;
  buf.names.resize(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) buf.names[i] = cstr(names[i]);
  point(out.joint_names, buf.names.data(), buf.names.size());
  point(out.position, const_cast<double*>(s.q.data()), static_cast<std::size_t>(s.q.size()));
  point(out.velocity, const_cast<double*>(s.dq.data()), static_cast<std::size_t>(s.dq.size()));
  point(out.torque, const_cast<double*>(s.tau.data()), static_cast<std::size_t>(s.tau.size()));
  for (int i = 0; i < 3; ++i) {
    out.com[i] = s.com[i];
    out.com_velocity[i] = s.com_velocity[i];
  }
  for (int i = 0; i < 6; ++i) out.momentum[i] = s.momentum[i];
  buf.contacts.resize(s.contacts.size());
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const core::ContactWrench& w = s.contacts[i];
    corniche_msg_ContactWrench& o = buf.contacts[i];
    o.robot_surface = cstr(w.robot_surface);
    o.environment_surface = cstr(w.environment_surface);
    to_idl(w.pose, o.pose);
    for (int k = 0; k < 3; ++k) {
      o.force[k] = w.force[k];
      o.torque[k] = w.torque[k];
    }
  }
  point(out.contacts, buf.contacts.data(), buf.contacts.size());
  out.phase = cstr(s.phase);
  out.active_stance = s.active_stance;
  out.stances_done = s.stances_done;
  out.stance_count = s.stances ? static_cast<uint32_t>(s.stances->stances.size()) : 0;
  out.stance_revision = s.stances ? s.stances->revision : 0;
  out.held_object = cstr(s.held_object);
  out.paused = s.paused;
  out.fallen = s.fallen;
  out.done = s.done;
  out.clock = static_cast<corniche_msg_ClockMode>(s.clock);
  out.realtime_factor = s.realtime_factor;
}

void to_idl_stances(const core::Snapshot& snap, const std::string& instance, StanceBuffers& buf,
                    corniche_msg_StanceSequence& out) {
  const core::StanceSequenceView& v = *snap.stances;
  const core::RobotLayout& layout = *snap.layout;
  std::memset(&out, 0, sizeof out);
  out.instance = cstr(instance);
  out.step = snap.step;
  out.revision = v.revision;
  out.scene = cstr(snap.scene->name);
  out.active = v.active;
  out.done = v.done;
  buf.polygons.resize(layout.surface_names.size());
  for (std::size_t i = 0; i < layout.surface_names.size(); ++i) {
    buf.polygons[i].clear();
    if (i < layout.surface_polygons.size()) {
      for (const Eigen::Vector2d& p : layout.surface_polygons[i]) {
        buf.polygons[i].push_back(corniche_msg_Point2{p.x(), p.y()});
      }
    }
  }
  const std::size_t n = v.stances.size();
  buf.stances.assign(n, corniche_msg_Stance{});
  buf.contacts.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const scene::Stance& s = v.stances[i];
    corniche_msg_Stance& o = buf.stances[i];
    o.label = cstr(s.label);
    buf.contacts[i].assign(s.contacts.size(), corniche_msg_Contact{});
    for (std::size_t k = 0; k < s.contacts.size(); ++k) {
      const scene::Contact& sc = s.contacts[k];
      corniche_msg_Contact& c = buf.contacts[i][k];
      c.robot_surface = cstr(sc.robot_surface);
      c.environment_surface = cstr(sc.environment_surface);
      to_idl(sc.pose, c.pose);
      // the friction in force: the contact's own, else the lower of the two surfaces'
      double mu = -1.0;
      if (const scene::Terrain* t = snap.scene->find_terrain(sc.environment_surface)) {
        mu = t->friction;
      } else if (const scene::Object* ob = snap.scene->find_object(sc.environment_surface)) {
        mu = ob->friction;
      }
      point(c.polygon, static_cast<corniche_msg_Point2*>(nullptr), 0);
      for (std::size_t r = 0; r < layout.surface_names.size(); ++r) {
        if (layout.surface_names[r] != sc.robot_surface) continue;
        if (r < layout.surface_friction.size()) {
          mu = mu < 0.0 ? layout.surface_friction[r] : std::min(mu, layout.surface_friction[r]);
        }
        point(c.polygon, buf.polygons[r].data(), buf.polygons[r].size());
      }
      c.friction = sc.friction ? *sc.friction : mu;
    }
    point(o.contacts, buf.contacts[i].data(), buf.contacts[i].size());
    o.has_com = s.com.has_value();
    if (s.com) {
      for (int k = 0; k < 3; ++k) o.com[k] = (*s.com)[k];
    }
    o.duration = s.duration ? *s.duration : -1.0;
    o.status = i < v.status.size() ? to_idl(v.status[i]) : corniche_msg_STANCE_FUTURE;
  }
  point(out.stances, buf.stances.data(), n);
}

void to_idl(const core::PlanView& p, const std::string& instance, PlanBuffers& buf,
            corniche_msg_PreviewPlan& out) {
  std::memset(&out, 0, sizeof out);
  out.instance = cstr(instance);
  out.step = p.step;
  out.sim_time = p.sim_time;
  out.feasible = p.feasible;
  out.status = cstr(p.status);
  out.solve_ms = p.solve_ms;
  buf.samples.resize(p.samples.size());
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    const core::PlanSample& s = p.samples[i];
    corniche_msg_PlanSample& o = buf.samples[i];
    o.time = s.time;
    for (int k = 0; k < 3; ++k) {
      o.com[k] = s.com[k];
      o.com_velocity[k] = s.com_velocity[k];
      o.angular_momentum[k] = s.angular_momentum[k];
    }
    o.stance_index = s.stance;
  }
  point(out.samples, buf.samples.data(), buf.samples.size());
}

void to_idl(const core::Event& e, const std::string& instance, corniche_msg_Event& out) {
  out.instance = cstr(instance);
  out.seq = e.seq;
  out.step = e.step;
  out.sim_time = e.sim_time;
  out.kind = static_cast<corniche_msg_EventKind>(e.kind);
  out.stance_index = e.stance;
  out.subject = cstr(e.subject);
  out.message = cstr(e.message);
}

void to_idl(const core::Reply& r, const std::string& instance, corniche_msg_CommandReply& out) {
  out.instance = cstr(instance);
  out.id = r.id;
  out.client = cstr(r.client);
  out.code = static_cast<corniche_msg_ReplyCode>(r.code);
  out.step = r.step;
  out.field = cstr(r.field);
  out.message = cstr(r.message);
}

void to_joint_state(const core::Snapshot& s, JointStateBuffers& buf,
                    sensor_msgs_msg_dds__JointState_& out) {
  std::memset(&out, 0, sizeof out);
  const double t = s.sim_time;
  out.header.stamp.sec = static_cast<int32_t>(std::floor(t));
  out.header.stamp.nanosec = static_cast<uint32_t>((t - std::floor(t)) * 1e9);
  out.header.frame_id = cstr(buf.frame_id);
  const auto& names = s.layout->joint_names;
  buf.names.resize(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) buf.names[i] = cstr(names[i]);
  point(out.name, buf.names.data(), buf.names.size());
  point(out.position, const_cast<double*>(s.q.data()), static_cast<std::size_t>(s.q.size()));
  point(out.velocity, const_cast<double*>(s.dq.data()), static_cast<std::size_t>(s.dq.size()));
  point(out.effort, const_cast<double*>(s.tau.data()), static_cast<std::size_t>(s.tau.size()));
}

}  // namespace corniche::dds
