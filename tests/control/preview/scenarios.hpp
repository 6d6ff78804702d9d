// Hand-built stance sequences shared by the preview tests and benchmark (no scene file, no
// robot model): walking, the corniche (feet on a ridge, hand on a plank), carrying, and a
// four-contact stance (feet and both hands on a table).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "control/preview/schedule.hpp"
#include "control/stance/sequence.hpp"

namespace corniche::preview::testing {

inline constexpr double kMass = 50.0;

inline std::vector<Eigen::Vector2d> rectangle(double half_x, double half_y) {
  return {{-half_x, -half_y}, {half_x, -half_y}, {half_x, half_y}, {-half_x, half_y}};
}

/// A contact at world position p whose normal (contact z) is `normal`, with polygon size.
inline stance::Contact make_contact(const std::string& surface, const std::string& env,
                                    const Eigen::Vector3d& p, const Eigen::Vector3d& normal,
                                    double half_x, double half_y, double mu) {
  stance::Contact c;
  c.robot_surface = surface;
  c.environment_surface = env;
  c.pose = Eigen::Isometry3d::Identity();
  c.pose.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), normal.normalized())
          .toRotationMatrix();
  c.pose.translation() = p;
  c.friction = mu;
  c.polygon = rectangle(half_x, half_y);
  return c;
}

inline stance::Contact foot(const char* side, double x, double y, double z = 0.0) {
  return make_contact(side, "ground", {x, y, z}, Eigen::Vector3d::UnitZ(), 0.11, 0.06, 0.7);
}

/// Straight walk along x, feet 0.2 m apart: each step lands `length` ahead of the other foot.
inline std::vector<stance::Stance> walking_stances(int steps, double length = 0.2) {
  std::vector<stance::Stance> out;
  double xl = 0.0, xr = 0.0;
  auto ds = [&] {
    stance::Stance s;
    s.contacts = {foot("left_foot", xl, 0.1), foot("right_foot", xr, -0.1)};
    out.push_back(s);
  };
  ds();
  for (int i = 0; i < steps; ++i) {
    const bool right = i % 2 == 0;
    stance::Stance ss;
    ss.contacts = {right ? foot("left_foot", xl, 0.1) : foot("right_foot", xr, -0.1)};
    out.push_back(ss);
    // The moving foot lands `length` ahead of the other one, the last step alongside it.
    const double other = right ? xl : xr;
    (right ? xr : xl) = i == steps - 1 ? other : other + length;
    ds();
  }
  return out;
}

/// The corniche: feet in line on a 15 cm ridge, left hand on a vertical plank at y = +0.45.
inline std::vector<stance::Stance> corniche_stances(int steps) {
  std::vector<stance::Stance> out;
  auto on_ridge = [](const char* s, double x) {
    return make_contact(s, "ridge", {x, 0.0, 0.0}, Eigen::Vector3d::UnitZ(), 0.11, 0.06, 0.7);
  };
  auto hand = [](double x) {
    return make_contact("left_hand", "plank", {x, 0.45, 1.0}, -Eigen::Vector3d::UnitY(), 0.05, 0.05,
                        0.8);
  };
  double xl = 0.15, xr = -0.15, xh = 0.1;
  auto stance_of = [&](bool l, bool r, bool h) {
    stance::Stance s;
    if (l) s.contacts.push_back(on_ridge("left_foot", xl));
    if (r) s.contacts.push_back(on_ridge("right_foot", xr));
    if (h) s.contacts.push_back(hand(xh));
    const double x = l && r ? 0.5 * (xl + xr) : (l ? xl : xr);
    s.com = Eigen::Vector3d(x, 0.05 * h, 0.8);
    s.com_given = true;
    out.push_back(s);
  };
  stance_of(true, true, false);
  stance_of(true, true, true);  // hand made
  for (int i = 0; i < steps; ++i) {
    const bool move_right = i % 2 == 0;
    stance_of(move_right, !move_right, true);  // release one foot (CoM over the others)
    (move_right ? xr : xl) += 0.3;
    stance_of(true, true, true);  // foot made ahead
  }
  return out;
}

/// Four contacts: both feet and both hands on a table in front (0.45 m ahead, 0.8 m high).
inline std::vector<stance::Stance> four_contact_stances() {
  std::vector<stance::Stance> out;
  stance::Stance s;
  s.contacts = {foot("left_foot", 0.0, 0.1), foot("right_foot", 0.0, -0.1)};
  s.com = {0.05, 0.0, 0.8};
  s.com_given = true;
  out.push_back(s);
  s.contacts.push_back(make_contact("left_hand", "table", {0.45, 0.25, 0.8},
                                    Eigen::Vector3d::UnitZ(), 0.05, 0.05, 0.6));
  out.push_back(s);
  s.contacts.push_back(make_contact("right_hand", "table", {0.45, -0.25, 0.8},
                                    Eigen::Vector3d::UnitZ(), 0.05, 0.05, 0.6));
  s.com = {0.15, 0.0, 0.75};
  out.push_back(s);
  s.com = {0.25, 0.0, 0.7};  // lean onto the table (support transition)
  out.push_back(s);
  s.com = {0.1, 0.0, 0.75};
  out.push_back(s);
  return out;
}

/// A vertical ladder in the plane x = 0.35 with rungs every 0.3 m: feet on rung tops (normal up,
/// 4 cm deep), hands hooked behind rungs (pulled toward the ladder, normal +x). `cycles` climbs
/// of one rung (right foot, left foot, right hand, left hand); the CoM rises 0.3 m per cycle.
inline std::vector<stance::Stance> ladder_stances(int cycles) {
  auto rung_foot = [](const char* s, double y, double z) {
    return make_contact(s, "rung", {0.33, y, z}, Eigen::Vector3d::UnitZ(), 0.02, 0.06, 0.7);
  };
  auto rung_hand = [](const char* s, double y, double z) {
    return make_contact(s, "rung", {0.35, y, z}, Eigen::Vector3d::UnitX(), 0.03, 0.03, 0.8);
  };
  double zl = 0.0, zr = 0.0, zlh = 1.2, zrh = 1.2;
  std::vector<stance::Stance> out;
  auto push = [&](bool lf, bool rf, bool lh, bool rh) {
    stance::Stance s;
    if (lf) s.contacts.push_back(rung_foot("left_foot", 0.15, zl));
    if (rf) s.contacts.push_back(rung_foot("right_foot", -0.15, zr));
    if (lh) s.contacts.push_back(rung_hand("left_hand", 0.2, zlh));
    if (rh) s.contacts.push_back(rung_hand("right_hand", -0.2, zrh));
    s.com = {0.15, 0.0, 0.25 * (zl + zr + zlh + zrh) - 0.05};
    s.com_given = true;
    out.push_back(s);
  };
  push(true, true, true, true);
  for (int c = 0; c < cycles; ++c) {
    push(true, false, true, true);
    zr += 0.3;
    push(true, true, true, true);
    push(false, true, true, true);
    zl += 0.3;
    push(true, true, true, true);
    push(true, true, true, false);
    zrh += 0.3;
    push(true, true, true, true);
    push(true, true, false, true);
    zlh += 0.3;
    push(true, true, true, true);
  }
  return out;
}

inline stance::StanceSequence timed(std::vector<stance::Stance> stances) {
  stance::SequenceOptions o;
  return stance::build_sequence(std::move(stances), o);
}

}  // namespace corniche::preview::testing
