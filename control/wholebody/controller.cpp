#include "control/wholebody/controller.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "control/model/all_terms.hpp"
#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/robot_description.hpp"
#include "control/preview/controller.hpp"
#include "control/preview/replan_start.hpp"
#include "control/preview/schedule.hpp"
#include "control/scene/scene.hpp"
#include "control/stance/from_scene.hpp"
#include "control/wholebody/posture.hpp"
#include "control/wholebody/stance_machine.hpp"
#include "control/wholebody/timing_ring.hpp"
#include "control/wholebody/wholebody_controller.hpp"

namespace corniche::wholebody {

const char* to_string(Status s) {
  switch (s) {
    case Status::Running:
      return "running";
    case Status::Holding:
      return "holding";
    case Status::Completed:
      return "completed";
    case Status::Failed:
      return "failed";
  }
  return "unknown";
}

const char* to_string(Phase p) {
  switch (p) {
    case Phase::Idle:
      return "idle";
    case Phase::Standing:
      return "standing";
    case Phase::Support:
      return "support";
    case Phase::MoveRelease:
      return "move_release";
    case Phase::MoveSwing:
      return "move_swing";
    case Phase::MoveApproach:
      return "move_approach";
    case Phase::PickupReach:
      return "pickup_reach";
    case Phase::PickupGrasp:
      return "pickup_grasp";
    case Phase::PickupLift:
      return "pickup_lift";
    case Phase::Releasing:
      return "releasing";
    case Phase::Done:
      return "done";
    case Phase::Failed:
      return "failed";
  }
  return "unknown";
}

MeasuredState MeasuredState::zeros(const model::Model& model, const model::RobotDescription& robot,
                                   const scene::Scene& scene) {
  MeasuredState m;
  m.q = Eigen::VectorXd::Zero(model.nq);
  m.q(6) = 1.0;
  m.v = Eigen::VectorXd::Zero(model.nv);
  m.surface_wrench.assign(robot.contacts.size(), Eigen::Matrix<double, 6, 1>::Zero());
  m.surface_in_contact.assign(robot.contacts.size(), false);
  Eigen::Matrix<double, 7, 1> pose = Eigen::Matrix<double, 7, 1>::Zero();
  pose(6) = 1.0;
  m.object_pose.assign(scene.objects.size(), pose);
  m.object_twist.assign(scene.objects.size(), Eigen::Matrix<double, 6, 1>::Zero());
  return m;
}

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// The frame a held object is carried in: the supports' midpoint, turned by their mean heading
// (x axes projected on the ground). On a single support the object comes over that foot
// (horizontally; the previous frame's height is kept): the CoM of robot + object has to be over
// the sole, and an object left at the previous midpoint (half a side step away) made the robot
// lean and crouch 15 cm to reach it across the support foot, and fall.
Eigen::Isometry3d carry_frame(const stance::Stance& s, const Eigen::Isometry3d& previous) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), heading = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& c : s.contacts) {
    if (c.on_object) continue;
    p += c.position();
    heading += c.pose.linear().col(0);
    ++n;
  }
  if (n == 0 || heading.head<2>().norm() < 1e-9) return previous;
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.translation() = p / n;
  if (n == 1) F.translation().z() = previous.translation().z();
  F.linear() =
      Eigen::AngleAxisd(std::atan2(heading.y(), heading.x()), Eigen::Vector3d::UnitZ()).matrix();
  return F;
}

// A released foot's place in the posture of the stance without it: this far over its last
// contact along the normal (m), as a soft target of this weight relative to the contacts'.
constexpr double kFreeFootClearance = 0.05;
constexpr double kFreeFootWeight = 0.1;

int count_on(const stance::Stance& s, const std::string& object) {
  int n = 0;
  for (const auto& c : s.contacts) n += c.on_object && c.environment_surface == object ? 1 : 0;
  return n;
}

}  // namespace

struct Controller::Impl {
  Impl(const model::Model& m, const model::RobotDescription& r, const scene::Scene& s,
       const ControllerConfig& c)
      : model(m),
        robot(r),
        scene(s),
        config(c),
        scene_stances(s.stances),
        wbc(m, r, c),
        machine(r, s, c),
        data_meas(m),
        preview(preview_settings(c)),
        plan(preview.make_plan()) {
    for (const auto& cs : r.contacts) {
      stance::RobotSurface rs;
      rs.name = cs.name;
      rs.link = cs.frame;
      for (const auto& v : cs.vertices) rs.polygon.push_back(v.head<2>());
      rs.friction = cs.friction;
      surfaces.push_back(rs);
    }
    for (const auto& o : s.objects) object_now.push_back(o.pose.isometry());
    rebuild(0);
    machine.set_object_goals(&object_goals);
    command.q_target = Eigen::VectorXd::Zero(m.nj);
    command.v_target = Eigen::VectorXd::Zero(m.nj);
    command.tau = Eigen::VectorXd::Zero(m.nj);
    q_int = r.q_half_sitting.tail(m.nj);
    v_int = Eigen::VectorXd::Zero(m.nj);
    qdd_int = Eigen::VectorXd::Zero(m.nj);
    q_wbc = r.q_half_sitting;
    v_wbc = Eigen::VectorXd::Zero(m.nv);
    ref.posture = r.q_half_sitting;
  }

  static preview::Settings preview_settings(const ControllerConfig& c) {
    preview::Settings s;
    s.replan_period = c.preview_period_steps * c.physics_dt;
    return s;
  }

  /// (Re)computes stances, their postures (from stance `from` on), the timed sequence and the
  /// preview schedule. Setup / command time only (allocates, may throw).
  void rebuild(std::size_t from) {
    // Collision dampers: the terrain minus the surfaces the (possibly edited) stances touch.
    wbc.set_collision_environment(scene, scene_stances);
    scene::Scene sc = scene;
    sc.stances = scene_stances;
    std::vector<stance::Stance> st = stance::stances_from_scene(sc, surfaces);
    if (st.empty()) throw std::runtime_error(scene.name + ": the scene has no stance");
    surface_index.assign(st.size(), {});
    pickup_stances.clear();
    for (std::size_t i = 0; i < st.size(); ++i)
      for (const auto& c : st[i].contacts) {
        int k = -1;
        for (std::size_t j = 0; j < robot.contacts.size(); ++j)
          if (robot.contacts[j].name == c.robot_surface) k = static_cast<int>(j);
        surface_index[i].push_back(k);
      }
    // Statically stable posture of every stance from its contacts (Section III-A). Contacts on
    // an object are written at the object's initial pose; from the stance after the grasp (the
    // first stance with two contacts on it) the object is carried: its hands follow the carry
    // frame of the supports, lifted by `lift_height`, and the stance CoM is the robot + object
    // CoM that the preview tracks after its mass switch (Section IV, third approach).
    postures.resize(st.size());
    object_goals.resize(st.size());
    Eigen::VectorXd q = robot.q_half_sitting;
    q.head<3>() = scene.robot.base.position;
    q.segment<4>(3) = scene.robot.base.orientation.coeffs();
    std::vector<stance::Pickup> pickups;
    struct Release {
      std::size_t stance;
      double mass;
      Eigen::Vector3d position;  ///< (3) the object put down, world
    };
    std::vector<Release> releases;
    const scene::Object* held = nullptr;
    int grasp = -1;
    Eigen::Isometry3d F = Eigen::Isometry3d::Identity(), F_grasp = F;
    for (std::size_t i = 0; i < st.size(); ++i) {
      F = carry_frame(st[i], F);
      if (held != nullptr && count_on(st[i], held->name) == 0) held = nullptr;
      if (held == nullptr)
        for (const auto& c : st[i].contacts) {
          const scene::Object* o = c.on_object ? scene.find_object(c.environment_surface) : nullptr;
          if (o == nullptr || count_on(st[i], o->name) < 2) continue;
          held = o;
          grasp = static_cast<int>(i);
          F_grasp = F;
          pickups.push_back({o->name, 0.0, o->mass, o->pose.position});
          pickup_stances.push_back(grasp);
          break;
        }
      // X_world_carried = F_i F_grasp⁻¹ Lift X_world_initial for the held object's contacts;
      // the stance before a hand lets go puts the object down (no lift: back at the grasp
      // height over the supports, e.g. on its pedestal).
      Eigen::Isometry3d carried = Eigen::Isometry3d::Identity();
      if (held != nullptr && static_cast<int>(i) > grasp) {
        const bool kept = i + 1 == st.size() || count_on(st[i + 1], held->name) >= 2;
        carried = F * F_grasp.inverse() *
                  Eigen::Translation3d(0.0, 0.0, kept ? config.machine.lift_height : 0.0);
      }
      ObjectGoal& goal = object_goals[i];
      goal = ObjectGoal{};
      if (held != nullptr) {
        const int o = object_index(held->name);
        const Eigen::Isometry3d Xg = static_cast<int>(i) > grasp
                                         ? carried * held->pose.isometry()
                                         : object_now[static_cast<std::size_t>(o)];
        goal.valid = true;
        goal.X_world_object = model::SE3{Xg.linear(), Xg.translation()};
        // The machine lets go of the object on reaching the stance before the one that opens a
        // hand: from then on the preview's model is the robot alone again (Section IV).
        if (static_cast<int>(i) > grasp && i + 1 < st.size() &&
            count_on(st[i + 1], held->name) < 2 &&
            (releases.empty() || static_cast<int>(releases.back().stance) < grasp))
          releases.push_back({i, held->mass, Xg.translation()});
      }
      if (i < from && postures[i].size() == model.nq) {
        q = postures[i];
        if (!st[i].com_given) st[i].com = posture_coms[i], st[i].com_given = true;
        continue;
      }
      std::vector<PostureContact> pc;
      for (std::size_t k = 0; k < st[i].contacts.size(); ++k) {
        const auto& c = st[i].contacts[k];
        PostureContact p;
        p.surface = surface_index[i][k];
        const bool on_held = held != nullptr && c.on_object && c.environment_surface == held->name;
        Eigen::Isometry3d X = c.pose;
        if (on_held && static_cast<int>(i) > grasp) {
          X = carried * c.pose;
        } else if (c.on_object) {
          // Not carried yet: the object where it is now (scene poses are at its initial pose).
          const int o = object_index(c.environment_surface);
          if (o >= 0) X = object_now[o] * scene.objects[o].pose.isometry().inverse() * c.pose;
        }
        p.X_world_contact = model::SE3{X.linear(), X.translation()};
        p.friction = c.friction;
        p.supports = !c.on_object;
        // A carried object hangs on the hands: its weight shared between them, in the posture's
        // equilibrium and static torques (JVRC-1's arms and support knee feel the 2 kg box).
        if (on_held && static_cast<int>(i) > grasp)
          p.load = held->mass * scene.gravity / std::max(1, count_on(st[i], held->name));
        pc.push_back(p);
      }
      // A foot the previous stance stood on and this one does not (released for a step): placed
      // kFreeFootClearance over where it was, as the release leaves it and its swing starts.
      // Left to the joint regularisation alone, JVRC-1's free leg in a carried single support
      // went 0.54 m forward and 0.22 m up (a counterweight to the box), and during the release
      // the posture task dragged the unloaded foot along the floor towards it.
      std::vector<PostureTarget> free_feet;
      if (i > 0)
        for (const auto& c : st[i - 1].contacts) {
          if (c.on_object) continue;
          bool kept = false;
          for (const auto& n : st[i].contacts) kept = kept || n.robot_surface == c.robot_surface;
          int k = -1;
          for (std::size_t j = 0; j < robot.contacts.size(); ++j)
            if (robot.contacts[j].name == c.robot_surface) k = static_cast<int>(j);
          if (kept || k < 0 || !is_foot_surface(k)) continue;
          PostureTarget t;
          t.frame = robot.contacts[static_cast<std::size_t>(k)].frame_id;
          t.X_world_frame =
              model::SE3{c.pose.linear(), c.position() + kFreeFootClearance * c.normal()};
          t.weight = kFreeFootWeight;
          free_feet.push_back(t);
        }
      PostureSettings ps;
      if (st[i].com_given) ps.com_weight = 10.0;
      const PostureResult r =
          generate_posture(robot, pc, free_feet, q, robot.q_half_sitting, ps, st[i].com);
      if (!r.ok)
        throw std::runtime_error(scene.name + ": no statically stable posture for stance " +
                                 std::to_string(i) + ": " + r.message);
      postures[i] = r.q;
      q = r.q;
      if (!st[i].com_given) {
        st[i].com = r.com;
        if (held != nullptr) {
          const double mr = model.total_mass, mo = held->mass;
          st[i].com = (mr * r.com + mo * (carried * held->pose.position)) / (mr + mo);
        }
        st[i].com_given = true;
      }
    }
    posture_coms.resize(st.size());
    for (std::size_t i = 0; i < st.size(); ++i) posture_coms[i] = st[i].com;
    stance::SequenceOptions opt;
    model::forwardKinematics(model, data_meas, postures[0]);
    model::updateFramePlacements(model, data_meas);
    for (const auto& c : robot.contacts)
      opt.initial_surface_positions[c.name] =
          data_meas.X_world_frame[static_cast<std::size_t>(c.frame_id)].p;
    seq = stance::build_sequence(std::move(st), opt, 0.0);
    // The preview's mass switch at the grasp stance, when the machine adds the object to the
    // whole-body QP (not at the first hand contact: one hand does not carry the object).
    for (std::size_t k = 0; k < pickups.size(); ++k)
      pickups[k].time = seq.times[static_cast<std::size_t>(pickup_stances[k])];
    // Carrying: keep every stance CoM in the reference path (Section III-C's gross segments):
    // the weight shifts of the carried side steps (~0.1 m) are within the default tolerance, and
    // a reference cutting across them pulled the CoM off the support foot.
    preview::ScheduleOptions sopt;
    if (!pickups.empty()) sopt.path_tolerance = 0.0;
    sopt.reference_window = config.replan.reference_window;
    schedule = preview::make_schedule(seq, model.total_mass, scene.gravity, pickups, sopt);
    for (const Release& r : releases)
      schedule.mass_changes.push_back({seq.times[r.stance], -r.mass, r.position});
    const std::string why = schedule.check();
    if (!why.empty()) throw std::runtime_error(scene.name + ": preview schedule: " + why);
  }

  /// True if robot.contacts[k] is a sole of the description's feet.
  bool is_foot_surface(int k) const {
    const std::string& frame = robot.contacts[static_cast<std::size_t>(k)].frame;
    for (const char* role : {"left_foot", "right_foot"}) {
      const auto it = robot.end_effectors.find(role);
      if (it != robot.end_effectors.end() && it->second == frame) return true;
    }
    return false;
  }

  int object_index(const std::string& name) const {
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].name == name) return static_cast<int>(i);
    return -1;
  }

  /// Replaces the stances after `target` by `tail` and rebuilds (restoring on failure).
  CommandReply replace_after(int target, std::vector<scene::Stance> tail);

  void fail(const std::string& why) {
    snapshot.status = Status::Failed;
    snapshot.phase = Phase::Failed;
    snapshot.failure = why;
  }

  void replan(const MeasuredState& m, double t) {
    const auto t0 = std::chrono::steady_clock::now();
    model::computeCentroidalMomentumTimeVariation(model, data_meas, m.q, m.v);
    preview::MeasuredState ps;
    ps.com = data_meas.com;
    ps.com_velocity = data_meas.hg.head<3>() / data_meas.mass;
    ps.angular_momentum = data_meas.hg.tail<3>();
    const int held = machine.held_object();
    if (held >= 0) {
      const double mo = scene.objects[static_cast<std::size_t>(held)].mass, mr = data_meas.mass;
      ps.com =
          (mr * ps.com + mo * m.object_pose[static_cast<std::size_t>(held)].head<3>()) / (mr + mo);
      ps.com_velocity =
          (mr * ps.com_velocity + mo * m.object_twist[static_cast<std::size_t>(held)].head<3>()) /
          (mr + mo);
    }
    // The replan's initial state (the preview's x̂0). From the measured state alone, every
    // persistent tracking lag becomes the next plan's start, and the whole-body CoM task sees no
    // error right after each replan: the lag accumulates (a ratchet). Measured per replan
    // (measured − previous plan at t, replan_*_offset; 13 Dec, server --until-done): JVRC-1's
    // flat walk at the paper's weights sags 1–13 mm per replan in single support and its plan
    // height goes 0.864 → 0.55 m by 2.3 s (fall); Mistral's offsets sum to −40 mm of height over
    // the flat walk and −89 mm over the carried stances, 0.5–3 mm per replan. So the start is the
    // previous plan's state at t (open-loop preview, the whole-body QP closing the loop, the
    // paper's two-level scheme), moved toward the measured state just enough to lie within
    // config.replan of it, per component in W (preview::replan_start): the bound is what keeps a
    // pushed robot replanned from where it is. Bounds 0 (the default) are the measured state;
    // measured alternatives and why the default stays there: config.hpp (ReplanSettings). With no
    // previous plan, or one of another mass (a pickup or release in between), the measured state.
    const preview::PlanPoint prev = plan.sample(t);
    const double m_model =
        data_meas.mass + (held >= 0 ? scene.objects[static_cast<std::size_t>(held)].mass : 0.0);
    if (plan.valid && std::abs(prev.mass - m_model) < 1e-6 * m_model) {
      snapshot.replan_com_offset = ps.com - prev.com;
      snapshot.replan_velocity_offset = ps.com_velocity - prev.com_velocity;
      snapshot.replan_momentum_offset = ps.angular_momentum - prev.angular_momentum;
      const ReplanSettings& c = config.replan;
      const preview::StartBounds b{c.com_horizontal, c.com_axis, c.velocity_horizontal,
                                   c.velocity_axis, c.angular_momentum};
      ps = preview::replan_start(ps, prev, schedule.frame, b);
    } else {
      snapshot.replan_com_offset.setZero();
      snapshot.replan_velocity_offset.setZero();
      snapshot.replan_momentum_offset.setZero();
    }
    const preview::ReplanResult r = preview.replan(schedule, t, ps, plan);
    preview_ring.push(ms_since(t0));
    if (!r.ok()) {
      ++preview_failures;
      if (!plan.valid)
        fail(std::string("preview: ") + preview::to_string(r.status) + ": " + r.reason);
    }
  }

  /// One physics step of the joint command from the last whole-body q̈ (semi-implicit Euler,
  /// as the whole-body step's damper bounds assume: v grows by q̈ dt each physics step).
  void integrate(double dt) {
    v_int.noalias() += dt * qdd_int;
    q_int.noalias() += dt * v_int;
    q_int = q_int.cwiseMax(model.q_lower).cwiseMin(model.q_upper);
    command.q_target = q_int;
    command.v_target = v_int;
  }

  void hold() {
    qdd_int.setZero();
    v_int.setZero();
    command.q_target = q_int;
    command.v_target.setZero();
  }

  const JointCommand& update(const MeasuredState& m, double t_abs) {
    if (!started) {
      t_start = t_abs;
      started = true;
    }
    const double t = t_abs - t_start;
    snapshot.time = t;
    for (std::size_t i = 0; i < object_now.size() && i < m.object_pose.size(); ++i) {
      const auto& p = m.object_pose[i];
      object_now[i].linear() = Eigen::Quaterniond(p(6), p(3), p(4), p(5)).normalized().matrix();
      object_now[i].translation() = p.head<3>();
    }
    ++step;
    if (snapshot.status == Status::Failed || snapshot.status == Status::Completed) return command;
    // Whole-body rate (the paper's HRP-2 runs its lower level at 200 Hz): the QP every N physics
    // steps; in between, the joint command is integrated at the physics rate from the last q̈ so
    // that the PD loop sees a smooth reference, not a staircase held for N steps.
    const int n_wbc = std::max(1, config.wbc_period_steps);
    if ((step - 1) % n_wbc != 0) {
      integrate(config.physics_dt);
      return command;
    }
    const double dt = config.physics_dt * n_wbc;

    // Fall: the base too low over the lowest current support (hands on a high plank or on an
    // object do not count: a crouched robot is not a fallen one).
    {
      const int nu = std::min(machine.state().transition, static_cast<int>(seq.stances.size()) - 1);
      double zs = std::numeric_limits<double>::infinity();
      bool any = false;
      for (const auto& c : seq.stances[static_cast<std::size_t>(nu)].contacts)
        if (!c.on_object) zs = std::min(zs, c.position().z()), any = true;
      if (any && m.q(2) - zs < config.machine.fall_height) {
        fail("fell: base " + std::to_string(m.q(2) - zs) + " m over the lowest support");
        return command;
      }
    }
    machine.advance(t, m, wbc.data());
    if (machine.state().failed) {
      fail(machine.state().failure);
      hold();
      return command;
    }
    // Once per preview period, at the first whole-body step of that period (N need not divide it).
    if (!plan.valid || (step - 1) % std::max(1, config.preview_period_steps) < n_wbc) replan(m, t);
    if (snapshot.status == Status::Failed) return command;

    // References: the preview plan sample, the target stance's posture, the machine's contacts.
    const preview::PlanPoint pp = plan.sample(t);
    ref.com = pp.com;
    ref.com_velocity = pp.com_velocity;
    ref.com_acceleration = pp.com_acceleration;
    ref.angular_momentum.setZero();
    ref.angular_momentum_rate.setZero();
    if (config.gains.momentum_from_plan) {
      ref.angular_momentum = pp.angular_momentum;
      ref.angular_momentum_rate = pp.angular_momentum_rate;
    }
    ref.angular_momentum_rate.z() = pp.lz_dot;
    const int last = static_cast<int>(seq.stances.size()) - 1;
    ref.posture =
        postures[static_cast<std::size_t>(std::min(machine.state().transition + 1, last))];
    machine.fill(t, m, wbc.data(), ref);

    // Linearisation point: measured base, internally integrated joints (or all measured).
    q_wbc = m.q;
    v_wbc = m.v;
    if (config.internal_joint_state) {
      q_wbc.tail(model.nj) = q_int;
      v_wbc.tail(model.nj) = v_int;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const qp::Result r = wbc.step(q_wbc, v_wbc, ref, dt);
    wbc_ring.push(ms_since(t0));
    if (r.status == qp::Status::Optimal) {
      consecutive_failures = 0;
      qdd_int = wbc.qdd().tail(model.nj);
      integrate(config.physics_dt);
      command.tau = wbc.tau();
      snapshot.status = Status::Running;
    } else {
      ++snapshot.qp_failures;
      ++consecutive_failures;
      hold();
      snapshot.status = Status::Holding;
      snapshot.failure =
          std::string("whole-body QP: ") + qp::to_string(r.status) + " (" + r.message + ")";
      if (consecutive_failures > config.machine.max_qp_failures) {
        fail(snapshot.failure);
        return command;
      }
    }
    // Snapshot: phase, CoM, L̇z by finite difference of the whole-body momentum (Fig. 5).
    const double lz = wbc.angular_momentum().z();
    snapshot.lz_dot_wholebody = have_lz ? (lz - last_lz) / dt : 0.0;
    last_lz = lz;
    have_lz = true;
    snapshot.lz_dot_preview = pp.lz_dot;
    snapshot.phase = machine.state().phase;
    snapshot.stance_index = std::min(machine.state().transition, last);
    snapshot.target_stance = std::min(machine.state().transition + 1, last);
    if (machine.state().finished) snapshot.target_stance = snapshot.stance_index = last;
    snapshot.phase_time = t - machine.state().phase_start;
    // The CoM the preview plans and the QP tracks: robot + held object (Section IV). Reported
    // alone, the robot's CoM sat a constant m_o/(m_r + m_o)·(p_o − c_r) ≈ (11, 0, 6) mm off the
    // plan while the 2 kg box was carried (com_rms 12.7 mm on carry for a ~2 mm tracking error).
    snapshot.com_measured = wbc.data().com;
    if (const int h = machine.held_object(); h >= 0 && h < static_cast<int>(m.object_pose.size())) {
      const double mo = scene.objects[static_cast<std::size_t>(h)].mass, mr = wbc.data().mass;
      snapshot.com_measured =
          (mr * snapshot.com_measured + mo * m.object_pose[static_cast<std::size_t>(h)].head<3>()) /
          (mr + mo);
    }
    snapshot.com_plan = pp.com;
    snapshot.com_velocity_plan = pp.com_velocity;
    snapshot.holding_object = machine.held_object();
    snapshot.plan = &plan;
    snapshot.sequence = &seq;
    if (machine.state().finished && t >= seq.end_time() + config.machine.settle_time) {
      snapshot.status = Status::Completed;
      snapshot.phase = Phase::Done;
    }
    return command;
  }

  const model::Model& model;
  const model::RobotDescription& robot;
  const scene::Scene& scene;
  ControllerConfig config;
  std::vector<scene::Stance> scene_stances;
  std::vector<stance::RobotSurface> surfaces;
  std::vector<std::vector<int>> surface_index;
  std::vector<Eigen::VectorXd> postures;
  std::vector<Eigen::Vector3d> posture_coms;
  std::vector<int> pickup_stances;            ///< grasp stance of each pickup (rebuild)
  std::vector<Eigen::Isometry3d> object_now;  ///< latest measured object poses (scene order)
  PickupReach reach;                          ///< commanded pickups
  std::vector<ObjectGoal> object_goals;       ///< per stance: where the held object goes
  stance::StanceSequence seq;
  preview::Schedule schedule;
  WholeBodyController wbc;
  StanceMachine machine;
  model::Data data_meas;
  preview::PreviewController preview;
  preview::PreviewPlan plan;
  WholeBodyReference ref;
  JointCommand command;
  Snapshot snapshot;
  Eigen::VectorXd q_int, v_int, q_wbc, v_wbc;
  Eigen::VectorXd qdd_int;  ///< (nj) q̈ of the last whole-body step, integrated between steps
  TimingRing wbc_ring, preview_ring{4096};
  long step = 0;
  bool started = false;
  double t_start = 0.0;
  int consecutive_failures = 0, preview_failures = 0;
  double last_lz = 0.0;
  bool have_lz = false;
};

Controller::Controller(const model::Model& model, const model::RobotDescription& robot,
                       const scene::Scene& scene, const ControllerConfig& config)
    : impl_(std::make_unique<Impl>(model, robot, scene, config)) {}

Controller::~Controller() = default;

void Controller::reset(const MeasuredState& measured) {
  Impl& s = *impl_;
  s.q_int = measured.q.tail(s.model.nj);
  s.v_int.setZero();
  s.command.q_target = s.q_int;
  s.command.v_target.setZero();
  s.command.tau.setZero();
  s.snapshot = Snapshot{};
  s.snapshot.phase = Phase::Standing;
  s.snapshot.sequence = &s.seq;
  s.snapshot.plan = &s.plan;
  s.step = 0;
  s.started = false;
  s.consecutive_failures = 0;
  s.have_lz = false;
  s.plan.valid = false;
  s.preview.reset_warm_start();
  s.wbc_ring.clear();
  s.preview_ring.clear();
  // Kinematics at the measured state for the machine's first swing plans.
  s.wbc.update_model(measured.q, measured.v);
  s.machine.start(s.seq, s.surface_index, 0.0);
}

const JointCommand& Controller::update(const MeasuredState& measured, double t) {
  return impl_->update(measured, t);
}

const Snapshot& Controller::snapshot() const {
  return impl_->snapshot;
}

Timings Controller::timings() const {
  Timings t;
  t.wbc_ms_median = impl_->wbc_ring.median();
  t.wbc_ms_p99 = impl_->wbc_ring.quantile(0.99);
  t.preview_ms_median = impl_->preview_ring.median();
  t.wbc_cycles = impl_->wbc_ring.total();
  t.preview_replans = impl_->preview_ring.total();
  t.wbc_ms_total = impl_->wbc_ring.sum();
  t.preview_ms_total = impl_->preview_ring.sum();
  return t;
}

CommandReply Controller::edit_stance(int index, const scene::Stance& stance) {
  Impl& s = *impl_;
  const int first = s.snapshot.target_stance + 1;
  if (index < first || index >= static_cast<int>(s.scene_stances.size()))
    return {false, "stance " + std::to_string(index) +
                       " is not editable (first editable: " + std::to_string(first) + ")"};
  const auto saved = s.scene_stances;
  s.scene_stances[static_cast<std::size_t>(index)] = stance;
  try {
    s.rebuild(static_cast<std::size_t>(index));
  } catch (const std::exception& e) {
    s.scene_stances = saved;
    s.rebuild(static_cast<std::size_t>(index));
    return {false, e.what()};
  }
  s.plan.valid = false;  // replan at the next update
  return {true, ""};
}

namespace {

scene::Contact scene_contact(const std::string& surface, const std::string& object,
                             const Eigen::Isometry3d& X) {
  scene::Contact c;
  c.robot_surface = surface;
  c.environment_surface = object;
  c.pose.position = X.translation();
  c.pose.orientation = Eigen::Quaterniond(X.linear()).normalized();
  return c;
}

int count_on_scene(const scene::Stance& s, const std::string& object) {
  int n = 0;
  for (const auto& c : s.contacts) n += c.environment_surface == object ? 1 : 0;
  return n;
}

}  // namespace

CommandReply Controller::Impl::replace_after(int target, std::vector<scene::Stance> tail) {
  const std::size_t first = static_cast<std::size_t>(target) + 1;
  const auto saved = scene_stances;
  scene_stances.resize(first);
  for (auto& st : tail) scene_stances.push_back(std::move(st));
  try {
    rebuild(first);
  } catch (const std::exception& e) {
    scene_stances = saved;
    rebuild(first);
    return {false, e.what()};
  }
  machine.resume(static_cast<int>(first));
  if (snapshot.status == Status::Completed) snapshot.status = Status::Running;
  plan.valid = false;  // replan at the next update
  return {true, ""};
}

CommandReply Controller::pickup(const std::string& object) {
  Impl& s = *impl_;
  const scene::Object* o = s.scene.find_object(object);
  if (o == nullptr) return {false, "unknown object '" + object + "'"};
  if (!o->pickable) return {false, "object '" + object + "' is not pickable"};
  if (s.snapshot.status == Status::Failed) return {false, "the controller has failed"};
  if (s.machine.held_object() >= 0)
    return {false, "already holding '" +
                       s.scene.objects[static_cast<std::size_t>(s.machine.held_object())].name +
                       "'"};
  const int last = static_cast<int>(s.scene_stances.size()) - 1;
  const int target = std::min(s.machine.state().transition + 1, last);
  for (int i = target; i <= last; ++i)
    if (count_on_scene(s.scene_stances[static_cast<std::size_t>(i)], object) >= 2)
      return {true, ""};  // the sequence already takes it (from stance i): nothing to change
  int lh = -1, rh = -1;
  for (std::size_t i = 0; i < s.robot.contacts.size(); ++i) {
    if (s.robot.contacts[i].name == "left_hand") lh = static_cast<int>(i);
    if (s.robot.contacts[i].name == "right_hand") rh = static_cast<int>(i);
  }
  if (lh < 0 || rh < 0) return {false, "the robot has no left_hand/right_hand contact surfaces"};
  const scene::Stance& here = s.scene_stances[static_cast<std::size_t>(target)];
  for (const auto& c : here.contacts)
    if (c.robot_surface == "left_hand" || c.robot_surface == "right_hand")
      return {false, "the hands are busy in stance " + std::to_string(target)};
  // Where the object is from the supports of the stance it is taken from (x forward, y left).
  const stance::Stance& st = s.seq.stances[static_cast<std::size_t>(target)];
  int supports = 0;
  for (const auto& c : st.contacts) supports += c.on_object ? 0 : 1;
  if (supports < 2) return {false, "a pickup starts from a stance with two supports"};
  const Eigen::Isometry3d F = carry_frame(st, Eigen::Isometry3d::Identity());
  const int oi = s.object_index(object);
  const Eigen::Isometry3d Xo = s.object_now[static_cast<std::size_t>(oi)];
  const Eigen::Vector3d d = F.inverse() * Xo.translation();
  const PickupReach& r = s.reach;
  char where[200];
  std::snprintf(where, sizeof where,
                "'%s' is %.2f m ahead, %.2f m left, %.2f m up from the feet (reach: %.2f-%.2f "
                "ahead, |left| <= %.2f, %.2f-%.2f up)",
                object.c_str(), d.x(), d.y(), d.z(), r.ahead_min, r.ahead_max, r.lateral_max,
                r.height_min, r.height_max);
  if (d.x() < r.ahead_min || d.x() > r.ahead_max || std::abs(d.y()) > r.lateral_max ||
      d.z() < r.height_min || d.z() > r.height_max)
    return {false, std::string("out of reach: ") + where};
  // The palms on the two faces of the object across the robot's left-right axis: palm z along
  // the face's outward normal (out of the object into the hand), palm x up.
  const Eigen::Vector3d left = F.linear().col(1);
  int k = 0;
  double best = -1.0;
  for (int j = 0; j < 3; ++j) {
    const double a = std::abs(Xo.linear().col(j).dot(left));
    if (std::abs(Xo.linear().col(j).z()) < 0.5 && a > best) best = a, k = j;
  }
  const Eigen::Vector3d axis =
      (Xo.linear().col(k).dot(left) >= 0.0 ? 1.0 : -1.0) * Xo.linear().col(k);
  const double half = 0.5 * o->size(k);
  if (2.0 * half > r.hand_span_max)
    return {false, "out of reach: '" + object + "' is " + std::to_string(2.0 * half) +
                       " m wide between the hands (at most " + std::to_string(r.hand_span_max) +
                       " m)"};
  auto palm = [&](double side) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d z = side * axis, x = Eigen::Vector3d::UnitZ();
    X.linear() << x, z.cross(x), z;
    // Near the face's edge towards the robot: the forearms then stay beside or behind the
    // object instead of crossing it (the posture generator knows no collisions).
    const Eigen::Vector3d fwd = axis.cross(Eigen::Vector3d::UnitZ()).normalized();
    const double depth =
        0.5 * o->size.cwiseProduct((Xo.linear().transpose() * fwd).cwiseAbs()).sum();
    X.translation() =
        Xo.translation() + side * half * axis - std::max(0.0, depth - r.grasp_from_back) * fwd;
    // Scene contacts on objects are written at the object's initial pose.
    return o->pose.isometry() * Xo.inverse() * X;
  };
  const scene::Contact cl = scene_contact("left_hand", object, palm(1.0));
  const scene::Contact cr = scene_contact("right_hand", object, palm(-1.0));
  // Reach (left palm), grasp (right palm), lift; the later stances keep both palms on it.
  std::vector<scene::Stance> tail;
  scene::Stance a = here;
  a.com.reset();
  a.contacts.push_back(cl);
  a.label = "reach " + object;
  const double late =
      std::max(0.0, s.snapshot.time - s.seq.times[static_cast<std::size_t>(target)]);
  a.duration = r.reach_time + late;
  scene::Stance b = a;
  b.contacts.push_back(cr);
  b.label = "grasp " + object;
  b.duration = r.reach_time;
  scene::Stance c = b;
  c.label = "lift " + object;
  c.duration = r.lift_time;
  tail.push_back(a);
  tail.push_back(b);
  tail.push_back(c);
  for (int i = target + 1; i <= last; ++i) {
    scene::Stance n = s.scene_stances[static_cast<std::size_t>(i)];
    n.contacts.push_back(cl);
    n.contacts.push_back(cr);
    tail.push_back(std::move(n));
  }
  CommandReply rep = s.replace_after(target, std::move(tail));
  if (!rep.accepted) rep.reason = "out of reach: no posture takes '" + object + "': " + rep.reason;
  return rep;
}

CommandReply Controller::release(const std::string& object) {
  Impl& s = *impl_;
  const int held = s.machine.held_object();
  const int last = static_cast<int>(s.scene_stances.size()) - 1;
  const int target = std::min(s.machine.state().transition + 1, last);
  if (held < 0) {
    for (int i = target; i <= last; ++i)
      if (count_on_scene(s.scene_stances[static_cast<std::size_t>(i)], object) > 0)
        return {false, "'" + object + "' is not held yet (its pickup is under way)"};
    return {false, "no object is held"};
  }
  const std::string& name = s.scene.objects[static_cast<std::size_t>(held)].name;
  if (!object.empty() && object != name)
    return {false, "'" + object + "' is not held (holding '" + name + "')"};
  const scene::Stance& here = s.scene_stances[static_cast<std::size_t>(target)];
  if (count_on_scene(here, name) < 2)
    return {false, "stance " + std::to_string(target) + " is already letting go of '" + name + "'"};
  // Put down (the same contacts: the posture lowers the object back to its grasp height over
  // the supports), open one hand, then the other; the later stances without the object.
  std::vector<scene::Stance> tail;
  scene::Stance down = here;
  down.com.reset();
  down.label = "put " + name + " down";
  down.duration = s.reach.lift_time +
                  std::max(0.0, s.snapshot.time - s.seq.times[static_cast<std::size_t>(target)]);
  tail.push_back(down);
  scene::Stance open = down;
  open.label = "open the hands";
  open.duration.reset();
  for (int hand = 0; hand < 2; ++hand) {
    for (auto it = open.contacts.begin(); it != open.contacts.end(); ++it)
      if (it->environment_surface == name) {
        open.contacts.erase(it);
        break;
      }
    tail.push_back(open);
  }
  for (int i = target + 1; i <= last; ++i) {
    scene::Stance n = s.scene_stances[static_cast<std::size_t>(i)];
    std::erase_if(n.contacts,
                  [&](const scene::Contact& c) { return c.environment_surface == name; });
    n.com.reset();
    tail.push_back(std::move(n));
  }
  return s.replace_after(target, std::move(tail));
}

PickupReach& Controller::pickup_reach() {
  return impl_->reach;
}

const ControllerConfig& Controller::config() const {
  return impl_->config;
}

const std::vector<scene::Stance>& Controller::stances() const {
  return impl_->scene_stances;
}

CommandReply Controller::replace_future_stances(int first, const std::vector<scene::Stance>& tail,
                                                const MeasuredState& measured) {
  Impl& s = *impl_;
  const int n = static_cast<int>(s.scene_stances.size());
  const int target = std::min(s.machine.state().transition + 1, n - 1);
  if (first <= target || first > n)
    return {false, "stance " + std::to_string(first) + " is not editable (first editable: " +
                       std::to_string(target + 1) + ", " + std::to_string(n) + " stances)"};
  if (first + static_cast<int>(tail.size()) < 1) return {false, "the sequence would be empty"};
  const std::vector<scene::Stance> saved(s.scene_stances.begin() + first, s.scene_stances.end());
  CommandReply rep = s.replace_after(first - 1, tail);
  if (!rep.accepted) return rep;
  // The preview's own verdict on the edited sequence (not a geometric screen): plan it once in
  // receding windows from the measured state now to the end of the sequence, each window
  // starting from the previous window's plan half a horizon later (as the replans will, minus
  // the tracking errors). A separate controller: the live one keeps its plan and warm start.
  preview::PreviewController check(Impl::preview_settings(s.config));
  preview::PreviewPlan plan = check.make_plan();
  model::computeCentroidalMomentumTimeVariation(s.model, s.data_meas, measured.q, measured.v);
  preview::MeasuredState ps;
  ps.com = s.data_meas.com;
  ps.com_velocity = s.data_meas.hg.head<3>() / s.data_meas.mass;
  ps.angular_momentum = s.data_meas.hg.tail<3>();
  const int held = s.machine.held_object();
  if (held >= 0) {  // the preview model is robot + object while it is held (Section IV)
    const auto h = static_cast<std::size_t>(held);
    const double mo = s.scene.objects[h].mass, mr = s.data_meas.mass;
    ps.com = (mr * ps.com + mo * measured.object_pose[h].head<3>()) / (mr + mo);
    ps.com_velocity = (mr * ps.com_velocity + mo * measured.object_twist[h].head<3>()) / (mr + mo);
  }
  const double horizon = check.settings().horizon, end = s.seq.end_time();
  std::string why;
  for (double t = s.snapshot.time;; t += 0.5 * horizon) {
    const preview::ReplanResult r = check.replan(s.schedule, t, ps, plan);
    if (!r.ok()) {
      char at[48];
      std::snprintf(at, sizeof at, " (window from t = %.2f s)", t);
      why = std::string("preview: ") + preview::to_string(r.status) + ": " + r.reason + at;
      break;
    }
    if (t + horizon >= end) break;
    const preview::PlanPoint p = plan.sample(t + 0.5 * horizon);
    ps.com = p.com;
    ps.com_velocity = p.com_velocity;
    ps.angular_momentum = p.angular_momentum;
  }
  if (why.empty()) return rep;
  s.replace_after(first - 1, saved);  // the sequence in force before the edit, rebuilt
  return {false, why};
}

}  // namespace corniche::wholebody
