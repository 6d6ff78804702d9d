#include "control/wholebody/stance_machine.hpp"

#include <algorithm>
#include <cmath>

#include "control/stance/approach.hpp"

namespace corniche::wholebody {

namespace {

model::SE3 to_se3(const Eigen::Isometry3d& X) {
  return model::SE3{X.linear(), X.translation()};
}

model::SE3 pose_se3(const Eigen::Matrix<double, 7, 1>& p) {
  const Eigen::Quaterniond q(p(6), p(3), p(4), p(5));
  return model::SE3{q.normalized().toRotationMatrix(), p.head<3>()};
}

constexpr double kGraspFrictionMargin = 0.5;
// Approach from above (stance::chord_passes_under): a link whose chord to the contact would
// enter the target surface's body (it starts beside and more than kUnderTolerance below the
// surface's plane, or beneath it) rises to kAboveClearance over the plane (first
// kAboveRiseFraction of the transition), moves across to over the contact point (until
// kAboveSwingFraction), then descends along the normal. Eq. (16) lifts the chord by only
// d⊥ |p1 − p0|: the corniche palms (Mistral's 0.22 m, JVRC-1's 0.03-0.07 m under the plank
// top, beside its end) landed on the plank's near edge 0.15-0.2 m short; a foot onto a step
// (its chord through the step's riser) also takes this path, a foot on its floor or onto a box
// of the same height does not. Contacts on objects keep eq. (16) (a grasp comes from outside
// the object's face).
constexpr double kUnderTolerance = 0.005;  // m
constexpr double kAboveClearance = 0.08;
constexpr double kAboveRiseFraction = 0.35;
constexpr double kAboveSwingFraction = 0.7;
// A released contact that the next transition does not make again (the corniche hand leaving
// the plank) withdraws kRetreatHeight along the surface normal over kRetreatTime, then stays
// there relative to the base: left to the posture task alone, the released palm was pulled down
// into the plank (100-170 N measured, up to 150 N sideways, none of it planned) and the soles
// slid under that load.
constexpr double kRetreatHeight = 0.1;  // m
constexpr double kRetreatTime = 0.6;    // s

}  // namespace

StanceMachine::StanceMachine(const model::RobotDescription& robot, const scene::Scene& scene,
                             const ControllerConfig& config)
    : robot_(robot),
      scene_(scene),
      config_(config),
      X_object_contact_(robot.contacts.size()),
      retreats_(robot.contacts.size()) {}

namespace {

model::SE3 base_pose(const MeasuredState& m) {
  const Eigen::Quaterniond q(m.q(6), m.q(3), m.q(4), m.q(5));
  return model::SE3{q.normalized().toRotationMatrix(), m.q.head<3>()};
}

}  // namespace

void StanceMachine::start_retreat(int surface, const Eigen::Vector3d& normal, double t,
                                  const MeasuredState& m, const model::Data& d) {
  if (surface < 0 || surface >= static_cast<int>(retreats_.size())) return;
  Retreat& r = retreats_[static_cast<std::size_t>(surface)];
  const model::SE3 B = base_pose(m);
  const int f = robot_.contacts[static_cast<std::size_t>(surface)].frame_id;
  r.active = true;
  r.start = t;
  r.X_base_link = B.inverse() * d.X_world_frame[static_cast<std::size_t>(f)];
  r.normal_base = B.R.transpose() * normal;
}

int StanceMachine::object_index(const std::string& name) const {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i)
    if (scene_.objects[i].name == name) return static_cast<int>(i);
  return -1;
}

void StanceMachine::start(const stance::StanceSequence& seq,
                          const std::vector<std::vector<int>>& surfaces, double t) {
  seq_ = &seq;
  surfaces_ = &surfaces;
  s_ = MachineState{};
  s_.phase_start = t;
  made_ = false;
  swing_ready_ = false;
  held_ = -1;
  begun_ = false;
  restart_ = false;
  for (auto& r : retreats_) r.active = false;
  s_.transition = 0;
  s_.phase = seq.stances.size() > 1 ? Phase::Support : Phase::Standing;
  swing_ready_ = false;
}

model::SE3 StanceMachine::contact_target(const stance::Contact& c, const MeasuredState& m) const {
  const model::SE3 X = to_se3(c.pose);
  if (!c.on_object) return X;
  const int o = object_index(c.environment_surface);
  if (o < 0 || o >= static_cast<int>(m.object_pose.size())) return X;
  // Scene poses on objects are given for the object's initial pose: follow the measured one.
  const scene::Pose& p0 = scene_.objects[static_cast<std::size_t>(o)].pose;
  const model::SE3 X0{p0.orientation.toRotationMatrix(), p0.position};
  return pose_se3(m.object_pose[static_cast<std::size_t>(o)]) * X0.inverse() * X;
}

bool StanceMachine::contact_measured(int surface, const MeasuredState& m) const {
  return surface >= 0 && surface < static_cast<int>(m.surface_in_contact.size()) &&
         m.surface_in_contact[static_cast<std::size_t>(surface)];
}

void StanceMachine::begin_transition(int nu, double t, const model::Data& d) {
  s_.transition = nu;
  s_.phase_start = t;
  X_object_from_ = X_object_measured_;
  if (held_ >= 0) {
    // Re-anchor the grasp: the palms' frames in the object frame as they are now, not as they
    // were at the grasp. The held box slips and turns in the palms (measured: it pitched 0.25
    // rad about the axis between them over the stair step, its CoM 0.1 m ahead of the palm
    // centres); with the grasp-time frames the palm targets of each transition started a slip
    // away from the palms (the object interpolation starts at its measured pose), so every
    // transition jerked the palms by the slip and the box slipped further. Re-anchored, the
    // targets start where the palms are and end with the box itself at its goal pose.
    for (std::size_t i = 0; i < seq_->stances[static_cast<std::size_t>(nu)].contacts.size(); ++i) {
      const stance::Contact& c = seq_->stances[static_cast<std::size_t>(nu)].contacts[i];
      if (!c.on_object || object_index(c.environment_surface) != held_) continue;
      const int s = (*surfaces_)[static_cast<std::size_t>(nu)][i];
      const int f = robot_.contacts[static_cast<std::size_t>(s)].frame_id;
      X_object_contact_[static_cast<std::size_t>(s)] =
          X_object_measured_.inverse() * d.X_world_frame[static_cast<std::size_t>(f)];
    }
  }
  made_ = false;
  swing_ready_ = false;
  const int last = static_cast<int>(seq_->stances.size()) - 1;
  if (nu >= last) {
    s_.phase = Phase::Standing;
    return;
  }
  const stance::Transition& tr = seq_->transitions[static_cast<std::size_t>(nu)];
  if (tr.kind == stance::TransitionKind::Support) {
    s_.phase = Phase::Support;
  } else if (tr.move == stance::MoveKind::Release) {
    s_.phase = Phase::MoveRelease;
  } else {
    s_.phase = Phase::MoveSwing;
    // The swing is recomputed from the link's actual position (Section III-B).
    const int surface =
        (*surfaces_)[static_cast<std::size_t>(nu + 1)][static_cast<std::size_t>(tr.moving_contact)];
    const int f = robot_.contacts[static_cast<std::size_t>(surface)].frame_id;
    retreats_[static_cast<std::size_t>(surface)].active = false;  // the swing takes the link
    const Eigen::Vector3d p = d.X_world_frame[static_cast<std::size_t>(f)].p;
    const stance::Contact& c = seq_->stances[static_cast<std::size_t>(nu + 1)]
                                   .contacts[static_cast<std::size_t>(tr.moving_contact)];
    swing_q0_ = Eigen::Quaterniond(d.X_world_frame[static_cast<std::size_t>(f)].R);
    swing_goal_ = c.position();
    descent_ = 0.0;
    rotation_start_ = t;
    const double t_end = std::max(tr.end, t + 0.1);
    const double depth = (c.position() - p).dot(c.normal());
    const scene::Terrain* terrain =
        c.on_object ? nullptr : scene_.find_terrain(c.environment_surface);
    const bool above =
        terrain != nullptr &&
        stance::chord_passes_under(p, c.position(), c.pose,
                                   stance::terrain_footprint(*terrain, c.pose), kUnderTolerance);
    if (above) {
      // A surface above the link (a hand onto the corniche plank): eq. (16)'s lift is
      // perpendicular to the chord, so the link would rise under the surface and push on its
      // underside or edge. Rise along n to clearance over the surface's plane, move across to
      // over the contact point, then come down along −n onto it (three smooth legs).
      const double t0 = std::max(t, tr.swing ? tr.swing->start_time() : t);
      descent_ = kAboveClearance;
      above_[0] = p;
      above_[1] = p + (depth + descent_) * c.normal();
      above_[2] = c.position() + descent_ * c.normal();
      above_times_[0] = t0;
      above_times_[1] = t0 + kAboveRiseFraction * (t_end - t0);
      above_times_[2] = t0 + kAboveSwingFraction * (t_end - t0);
      descent_start_ = above_times_[2];
      swing_ = stance::SwingTrajectory(above_[2], c.position(), c.normal(), descent_start_, t_end);
      rotation_end_ = descent_start_;
    } else if (tr.swing) {
      // eq. (16) from where the link is, not from where the plan assumed it would be
      swing_ = *tr.swing;
      swing_.restart(p, t);
      swing_goal_ = swing_.target();
      rotation_end_ = swing_.end_time();
    } else {
      swing_ = stance::SwingTrajectory(p, c.position(), c.normal(), t, t_end);
      rotation_end_ = t_end;
    }
    swing_end_ = descent_ > 0.0 ? t_end : swing_.end_time();
    swing_ready_ = true;
  }
}

void StanceMachine::resume(int first_new) {
  if (seq_ == nullptr || s_.failed) return;
  // Standing in the stance the new ones follow: its transition did not exist until now.
  if (s_.transition >= first_new - 1) restart_ = true;
  s_.finished = false;
}

void StanceMachine::advance(double t, const MeasuredState& m, const model::Data& d) {
  if (seq_ == nullptr || s_.failed || s_.finished) return;
  const int last = static_cast<int>(seq_->stances.size()) - 1;
  if (held_ >= 0 && held_ < static_cast<int>(m.object_pose.size()))
    X_object_measured_ = pose_se3(m.object_pose[static_cast<std::size_t>(held_)]);
  if (restart_ && s_.transition < last) {
    // Stances were appended after the one held: start the next transition from now.
    restart_ = false;
    begin_transition(s_.transition, t, d);
  }
  for (int guard = 0; guard < 4; ++guard) {
    const int nu = s_.transition;
    if (nu >= last) {
      s_.phase = Phase::Standing;
      s_.finished = t >= seq_->end_time();
      if (s_.finished) s_.phase = Phase::Done;
      return;
    }
    if (!begun_) {
      begun_ = true;
      begin_transition(0, t, d);
    }
    const stance::Transition& tr = seq_->transitions[static_cast<std::size_t>(nu)];
    const bool make = tr.kind == stance::TransitionKind::Move && tr.move == stance::MoveKind::Make;
    if (make && !swing_ready_) begin_transition(nu, t, d);
    if (make && !made_) {
      const int surface = (*surfaces_)[static_cast<std::size_t>(nu + 1)]
                                      [static_cast<std::size_t>(tr.moving_contact)];
      // Touching counts once the swing is mostly done (a scuff mid-swing is not a contact).
      const double late = tr.end - 0.2 * (tr.end - tr.start);
      if (t >= late && contact_measured(surface, m)) made_ = true;
      if (t >= tr.end && !made_) {
        s_.phase = Phase::MoveApproach;
        if (t > tr.end + config_.machine.contact_timeout) {
          s_.failed = true;
          s_.phase = Phase::Failed;
          s_.failure = "contact '" + robot_.contacts[static_cast<std::size_t>(surface)].name +
                       "' of stance " + std::to_string(nu + 1) + " not made within " +
                       std::to_string(config_.machine.contact_timeout) + " s of its time";
          return;
        }
      }
    }
    if (t < tr.end || (make && !made_)) return;
    // A released contact that the next transition does not make again withdraws from its
    // surface (kRetreatHeight).
    if (tr.kind == stance::TransitionKind::Move && tr.move == stance::MoveKind::Release &&
        tr.moving_contact >= 0) {
      const int surface =
          (*surfaces_)[static_cast<std::size_t>(nu)][static_cast<std::size_t>(tr.moving_contact)];
      bool remade = false;
      if (nu + 1 < last) {
        const stance::Transition& nx = seq_->transitions[static_cast<std::size_t>(nu + 1)];
        remade = nx.kind == stance::TransitionKind::Move && nx.move == stance::MoveKind::Make &&
                 (*surfaces_)[static_cast<std::size_t>(nu + 2)]
                             [static_cast<std::size_t>(nx.moving_contact)] == surface;
      }
      if (!remade)
        start_retreat(surface,
                      seq_->stances[static_cast<std::size_t>(nu)]
                          .contacts[static_cast<std::size_t>(tr.moving_contact)]
                          .normal(),
                      t, m, d);
    }
    // Transition complete: grasp bookkeeping (robot ↔ robot + object switch, Section IV).
    const stance::Stance& next = seq_->stances[static_cast<std::size_t>(nu + 1)];
    int grasp_object = -1, grasp_count = 0;
    for (const auto& c : next.contacts)
      if (c.on_object) {
        grasp_object = object_index(c.environment_surface);
        ++grasp_count;
      }
    if (held_ < 0 && grasp_object >= 0 && grasp_count >= 2) {
      held_ = grasp_object;
      const model::SE3 Xo = pose_se3(m.object_pose[static_cast<std::size_t>(held_)]);
      X_object_measured_ = Xo;
      for (std::size_t i = 0; i < next.contacts.size(); ++i) {
        if (!next.contacts[i].on_object) continue;
        const int s = (*surfaces_)[static_cast<std::size_t>(nu + 1)][i];
        const int f = robot_.contacts[static_cast<std::size_t>(s)].frame_id;
        X_object_contact_[static_cast<std::size_t>(s)] =
            Xo.inverse() * d.X_world_frame[static_cast<std::size_t>(f)];
      }
    } else if (held_ >= 0 && grasp_count == 0) {
      held_ = -1;
    }
    // Putting down: the object leaves the QP when the transition that opens a hand starts (its
    // weight is back on its support; the hands only press until they let go).
    if (held_ >= 0 && nu + 2 <= last) {
      int kept = 0;
      for (const auto& c : seq_->stances[static_cast<std::size_t>(nu + 2)].contacts)
        kept += c.on_object && object_index(c.environment_surface) == held_ ? 1 : 0;
      if (kept < 2) held_ = -1;
    }
    begin_transition(nu + 1, t, d);
  }
}

void StanceMachine::fill(double t, const MeasuredState& m, const model::Data& d,
                         WholeBodyReference& ref) {
  ref.n_contacts = 0;
  ref.n_targets = 0;
  ref.has_object = false;
  if (seq_ == nullptr) return;
  const int last = static_cast<int>(seq_->stances.size()) - 1;
  const int nu = std::min(s_.transition, last);
  const stance::Stance& st = seq_->stances[static_cast<std::size_t>(nu)];
  const stance::Transition* tr =
      nu < last ? &seq_->transitions[static_cast<std::size_t>(nu)] : nullptr;
  const TaskWeights& w = config_.weights;

  auto add_contact = [&](const stance::Contact& c, int surface, double unload) {
    if (ref.n_contacts >= kMaxContacts) return;
    ActiveContact& a = ref.contacts[static_cast<std::size_t>(ref.n_contacts++)];
    a = ActiveContact{};
    a.surface = surface;
    a.friction = c.friction;
    a.unload_weight = unload;
    if (c.on_object && held_ >= 0) {
      a.on_object = true;
      // The held object hangs on palm friction alone: plan with half of it, so that the
      // simulated palms (pressure unevenly spread) do not slip at the cone's edge.
      a.friction = kGraspFrictionMargin * c.friction;
      a.X_object_contact = X_object_contact_[static_cast<std::size_t>(surface)];
      a.normal_force_target = config_.machine.grasp_force;
      a.normal_force_weight = w.wrist_force;
    } else if (c.on_object) {
      // A grasp made before the object is held: press lightly, carry nothing.
      a.normal_force_target = 0.5 * config_.machine.grasp_force;
      a.normal_force_weight = w.wrist_force;
      a.unload_weight = std::max(unload, 1e-3);
    }
  };

  for (std::size_t i = 0; i < st.contacts.size(); ++i) {
    double unload = 0.0;
    if (tr != nullptr && tr->kind == stance::TransitionKind::Move &&
        tr->move == stance::MoveKind::Release && tr->moving_contact == static_cast<int>(i)) {
      // Unload the leaving contact over the second half of the transition.
      const double frac = (t - tr->start) / std::max(tr->end - tr->start, 1e-6);
      const double r = std::clamp(2.0 * frac - 1.0, 0.0, 1.0);
      unload = 1e-3 * r * r;
    }
    add_contact(st.contacts[i], (*surfaces_)[static_cast<std::size_t>(nu)][i], unload);
  }
  if (tr != nullptr && tr->kind == stance::TransitionKind::Move &&
      tr->move == stance::MoveKind::Make) {
    const stance::Contact& c = seq_->stances[static_cast<std::size_t>(nu + 1)]
                                   .contacts[static_cast<std::size_t>(tr->moving_contact)];
    const int surface = (*surfaces_)[static_cast<std::size_t>(nu + 1)]
                                    [static_cast<std::size_t>(tr->moving_contact)];
    if (made_) {
      add_contact(c, surface, 0.0);
    } else if (swing_ready_) {
      const model::SE3 X = contact_target(c, m);
      FrameTarget& ft = ref.targets[static_cast<std::size_t>(ref.n_targets++)];
      ft.frame = robot_.contacts[static_cast<std::size_t>(surface)].frame_id;
      const Eigen::Vector3d offset = X.p - swing_goal_;  // object moved since planning
      ft.position = swing_.position(t) + offset;
      ft.velocity = swing_.velocity(t);
      ft.acceleration = swing_.acceleration(t);
      if (descent_ > 0.0 && t <= descent_start_) {
        // Rise, then across: smooth (cubic) legs, at rest at each corner.
        const int leg = t < above_times_[1] ? 0 : 1;
        const double T = std::max(above_times_[leg + 1] - above_times_[leg], 1e-3);
        const double u = std::clamp((t - above_times_[leg]) / T, 0.0, 1.0);
        const Eigen::Vector3d dp = above_[leg + 1] - above_[leg];
        ft.position = above_[leg] + dp * (u * u * (3.0 - 2.0 * u)) + offset;
        ft.velocity = dp * (6.0 * u * (1.0 - u) / T);
        ft.acceleration = dp * ((6.0 - 12.0 * u) / (T * T));
      } else if (descent_ > 0.0) {
        ft.position = above_[2] + offset;
        ft.velocity.setZero();
        ft.acceleration.setZero();
        // Descent from above along −n, smooth (cubic) timing, zero velocity at both ends.
        const double T = std::max(swing_end_ - descent_start_, 1e-3);
        const double u = std::clamp((t - descent_start_) / T, 0.0, 1.0);
        const double inside = u < 1.0 ? 1.0 : 0.0;
        const Eigen::Vector3d n = X.R.col(2);
        ft.position -= n * (descent_ * u * u * (3.0 - 2.0 * u));
        ft.velocity = -n * (inside * descent_ * 6.0 * u * (1.0 - u) / T);
        ft.acceleration = -n * (inside * descent_ * (6.0 - 12.0 * u) / (T * T));
      }
      if (t > swing_end_) {
        // Approach: keep pressing slowly along the contact normal until the contact is felt.
        ft.position -= X.R.col(2) * config_.machine.approach_speed * (t - swing_end_);
        ft.velocity = -X.R.col(2) * config_.machine.approach_speed;
        ft.acceleration.setZero();
      }
      // The orientation turns from the link's at the swing start to the target's over the swing
      // (the target's from the first instant saturates the arm on the ~90° corniche palm turn).
      const double Tr = std::max(rotation_end_ - rotation_start_, 1e-3);
      const double ur = std::clamp((t - rotation_start_) / Tr, 0.0, 1.0);
      ft.rotation =
          swing_q0_.slerp(ur * ur * (3.0 - 2.0 * ur), Eigen::Quaterniond(X.R)).toRotationMatrix();
      ft.position_weight = w.target_position;
      ft.orientation_weight = w.target_orientation;
    }
  }
  (void)d;
  // Withdrawn links: along the normal from the release pose over retreat_time (smooth cubic),
  // then held there relative to the base (the body walks on, the link goes with it).
  const model::SE3 B = base_pose(m);
  for (std::size_t i = 0; i < retreats_.size(); ++i) {
    const Retreat& r = retreats_[i];
    if (!r.active || ref.n_targets >= kMaxFrameTargets) continue;
    bool in_use = false;  // a contact again (the retreat is cancelled at its swing start anyway)
    for (int k = 0; k < ref.n_contacts; ++k)
      in_use = in_use || ref.contacts[static_cast<std::size_t>(k)].surface == static_cast<int>(i);
    if (in_use) continue;
    const double T = kRetreatTime;
    const double u = std::clamp((t - r.start) / T, 0.0, 1.0);
    const Eigen::Vector3d n = B.R * r.normal_base;
    const model::SE3 X = B * r.X_base_link;
    FrameTarget& ft = ref.targets[static_cast<std::size_t>(ref.n_targets++)];
    ft.frame = robot_.contacts[i].frame_id;
    ft.position = X.p + n * (kRetreatHeight * u * u * (3.0 - 2.0 * u));
    ft.velocity = n * (kRetreatHeight * 6.0 * u * (1.0 - u) / T);
    ft.acceleration = n * (u < 1.0 ? kRetreatHeight * (6.0 - 12.0 * u) / (T * T) : 0.0);
    ft.rotation = X.R;
    ft.position_weight = w.target_position;
    ft.orientation_weight = w.target_orientation;
  }
  // Held object: both palms move it (rigidly, through the reciprocal contacts) from its pose at
  // the transition start to the goal of the target stance, with a smooth (quintic) timing.
  const int goal_stance = std::min(nu + 1, last);
  if (held_ >= 0 && goals_ != nullptr && goal_stance < static_cast<int>(goals_->size()) &&
      (*goals_)[static_cast<std::size_t>(goal_stance)].valid) {
    const model::SE3& G = (*goals_)[static_cast<std::size_t>(goal_stance)].X_world_object;
    const double t1 = tr != nullptr ? std::max(tr->end, s_.phase_start + 0.3) : s_.phase_start;
    const double T = std::max(t1 - s_.phase_start, 1e-3);
    const double u = std::clamp((t - s_.phase_start) / T, 0.0, 1.0);
    const double sv = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    const double dsv = 30.0 * u * u * (1.0 - u) * (1.0 - u) / T;
    const double ddsv = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (T * T);
    const Eigen::Vector3d dp = G.p - X_object_from_.p;
    const Eigen::Quaterniond q0(X_object_from_.R), q1(G.R);
    const model::SE3 Xo{q0.slerp(sv, q1).toRotationMatrix(), X_object_from_.p + sv * dp};
    for (int i = 0; i < ref.n_contacts && ref.n_targets < kMaxFrameTargets; ++i) {
      const ActiveContact& a = ref.contacts[static_cast<std::size_t>(i)];
      if (!a.on_object) continue;
      const model::SE3 X = Xo * a.X_object_contact;
      FrameTarget& ft = ref.targets[static_cast<std::size_t>(ref.n_targets++)];
      ft.frame = robot_.contacts[static_cast<std::size_t>(a.surface)].frame_id;
      ft.position = X.p;
      ft.velocity = dsv * dp;
      ft.acceleration = ddsv * dp;
      ft.rotation = X.R;
      ft.position_weight = w.target_position;
      ft.orientation_weight = w.target_position;
    }
  }
  if (held_ >= 0 && held_ < static_cast<int>(m.object_pose.size())) {
    const scene::Object& o = scene_.objects[static_cast<std::size_t>(held_)];
    ref.has_object = true;
    HeldObject& h = ref.object;
    h.mass = o.mass;
    const Eigen::Vector3d s2 = o.size.cwiseProduct(o.size);
    h.inertia = (o.mass / 12.0 * Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()))
                    .asDiagonal();
    const model::SE3 X = pose_se3(m.object_pose[static_cast<std::size_t>(held_)]);
    h.position = X.p;
    h.rotation = X.R;
    h.velocity = m.object_twist[static_cast<std::size_t>(held_)].head<3>();
    h.angular_velocity = m.object_twist[static_cast<std::size_t>(held_)].tail<3>();
  }
}

}  // namespace corniche::wholebody
