#include "control/wholebody/controller.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "control/model/all_terms.hpp"
#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/robot_description.hpp"
#include "control/preview/controller.hpp"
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
    rebuild(0);
    command.q_target = Eigen::VectorXd::Zero(m.nj);
    command.v_target = Eigen::VectorXd::Zero(m.nj);
    command.tau = Eigen::VectorXd::Zero(m.nj);
    q_int = r.q_half_sitting.tail(m.nj);
    v_int = Eigen::VectorXd::Zero(m.nj);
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
    scene::Scene sc = scene;
    sc.stances = scene_stances;
    std::vector<stance::Stance> st = stance::stances_from_scene(sc, surfaces);
    if (st.empty()) throw std::runtime_error(scene.name + ": the scene has no stance");
    surface_index.assign(st.size(), {});
    for (std::size_t i = 0; i < st.size(); ++i)
      for (const auto& c : st[i].contacts) {
        int k = -1;
        for (std::size_t j = 0; j < robot.contacts.size(); ++j)
          if (robot.contacts[j].name == c.robot_surface) k = static_cast<int>(j);
        surface_index[i].push_back(k);
      }
    // Statically stable posture of every stance from its contacts (Section III-A).
    postures.resize(st.size());
    Eigen::VectorXd q = robot.q_half_sitting;
    q.head<3>() = scene.robot.base.position;
    q.segment<4>(3) = scene.robot.base.orientation.coeffs();
    for (std::size_t i = 0; i < st.size(); ++i) {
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
        p.X_world_contact = model::SE3{c.pose.linear(), c.pose.translation()};
        p.friction = c.friction;
        p.supports = !c.on_object;
        pc.push_back(p);
      }
      PostureSettings ps;
      if (st[i].com_given) ps.com_weight = 10.0;
      const PostureResult r =
          generate_posture(robot, pc, {}, q, robot.q_half_sitting, ps, st[i].com);
      if (!r.ok)
        throw std::runtime_error(scene.name + ": no statically stable posture for stance " +
                                 std::to_string(i) + ": " + r.message);
      postures[i] = r.q;
      q = r.q;
      if (!st[i].com_given) st[i].com = r.com, st[i].com_given = true;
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
    const auto pickups = stance::pickups_from_sequence(seq, scene);
    schedule = preview::make_schedule(seq, model.total_mass, scene.gravity, pickups);
    const std::string why = schedule.check();
    if (!why.empty()) throw std::runtime_error(scene.name + ": preview schedule: " + why);
  }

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
    const preview::ReplanResult r = preview.replan(schedule, t, ps, plan);
    preview_ring.push(ms_since(t0));
    if (!r.ok()) {
      ++preview_failures;
      if (!plan.valid)
        fail(std::string("preview: ") + preview::to_string(r.status) + ": " + r.reason);
    }
  }

  void hold() {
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
    ++step;
    if (snapshot.status == Status::Failed || snapshot.status == Status::Completed) return command;
    if ((step - 1) % std::max(1, config.wbc_period_steps) != 0) return command;
    const double dt = config.physics_dt * std::max(1, config.wbc_period_steps);

    // Fall: the base too low over the current supports.
    {
      const int nu = std::min(machine.state().transition, static_cast<int>(seq.stances.size()) - 1);
      double zs = 0.0;
      int n = 0;
      for (const auto& c : seq.stances[static_cast<std::size_t>(nu)].contacts)
        if (!c.on_object) zs += c.position().z(), ++n;
      if (n > 0 && m.q(2) - zs / n < config.machine.fall_height) {
        fail("fell: base " + std::to_string(m.q(2) - zs / n) + " m over the supports");
        return command;
      }
    }
    machine.advance(t, m, wbc.data());
    if (machine.state().failed) {
      fail(machine.state().failure);
      hold();
      return command;
    }
    if (!plan.valid || (step - 1) % std::max(1, config.preview_period_steps) == 0) replan(m, t);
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
      const auto qdd = wbc.qdd().tail(model.nj);
      v_int += dt * qdd;
      q_int += dt * v_int;
      q_int = q_int.cwiseMax(model.q_lower).cwiseMin(model.q_upper);
      command.q_target = q_int;
      command.v_target = v_int;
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
    snapshot.com_measured = wbc.data().com;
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

CommandReply Controller::pickup(const std::string& object) {
  if (impl_->scene.find_object(object) == nullptr)
    return {false, "unknown object '" + object + "'"};
  return {false,
          "commanded pickups are not implemented: pickups follow the scene's stances (contacts "
          "on the object)"};
}

CommandReply Controller::release(const std::string& object) {
  if (impl_->machine.held_object() < 0) return {false, "no object is held"};
  return {false, "commanded release of '" + object +
                     "' is not implemented: releases follow the scene's stances"};
}

const ControllerConfig& Controller::config() const {
  return impl_->config;
}

}  // namespace corniche::wholebody
