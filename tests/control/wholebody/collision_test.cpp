// Collision distances and dampers, against independent references: closed-form distances
// (sphere-sphere, sphere-box regions, box-box face/edge/vertex, cylinder side/cap/rim,
// capsules on skew lines, half-spaces), random box pairs against a feature-by-feature distance
// (vertex-box closed forms and golden-section searches along edges: a second method), finite
// differences of d(q) for J_d and of ḋ(t) for J_d q̈ + J̇_d v on Mistral, and the damper row's bound.
#include "control/wholebody/collision.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "control/model/all_terms.hpp"
#include "control/model/configuration.hpp"
#include "control/scene/parse.hpp"
#include "tests/control/wholebody/box_distance_reference.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;
namespace cs = corniche::scene;
using corniche::test::box_box_by_features;
using corniche::test::point_box;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

Isometry3d pose(const Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d rot(double angle, const Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// Checks the witness points: on the right side, consistent with distance and normal.
void expect_consistent(const cw::Distance& d, double tol = 1e-7) {
  ASSERT_TRUE(d.valid);
  EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR((d.p_a - d.p_b).dot(d.normal), d.distance, tol);
  if (d.distance > 0) {
    EXPECT_NEAR((d.p_a - d.p_b).norm(), d.distance, tol);
  }
}

}  // namespace

TEST(ConvexDistance, SphereSphereIsCentreDistanceMinusRadii) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Vector3d ca(u(rng), u(rng), u(rng)), cb(u(rng), u(rng), u(rng));
    const double ra = 0.1 + 0.1 * std::abs(u(rng)), rb = 0.05 + 0.1 * std::abs(u(rng));
    const auto d =
        cw::distance(cw::ConvexShape::sphere(ra), pose(ca), cw::ConvexShape::sphere(rb), pose(cb));
    const double ref = (ca - cb).norm() - ra - rb;
    EXPECT_NEAR(d.distance, ref, 1e-9);
    expect_consistent(d);
    EXPECT_NEAR((d.p_a - ca).norm(), ra, 1e-9);
    EXPECT_LT((d.normal - (ca - cb).normalized()).norm(), 1e-9);
  }
  // Overlapping spheres: signed (penetration depth), from the point cores.
  const auto d = cw::distance(cw::ConvexShape::sphere(0.2), pose(Vector3d(0.1, 0, 0)),
                              cw::ConvexShape::sphere(0.3), pose(Vector3d::Zero()));
  EXPECT_NEAR(d.distance, 0.1 - 0.5, 1e-12);
  EXPECT_TRUE(d.valid);
}

TEST(ConvexDistance, SphereBoxFaceEdgeVertexRegions) {
  // Box 0.4 x 0.6 x 0.8 rotated arbitrarily; sphere centres placed in its local frame.
  const Vector3d size(0.4, 0.6, 0.8), h = 0.5 * size;
  const Eigen::Matrix3d R = rot(0.7, Vector3d(1, 2, 3));
  const Vector3d c(0.3, -0.2, 0.5);
  const double r = 0.05;
  const std::vector<Vector3d> local = {
      {0.1, 0.05, h.z() + 0.2},                   // face region
      {h.x() + 0.1, 0.0, h.z() + 0.1},            // edge region
      {h.x() + 0.1, -h.y() - 0.2, h.z() + 0.05},  // vertex region
      {-h.x() - 0.3, 0.1, -0.2},                  // another face
  };
  for (const Vector3d& l : local) {
    const Vector3d clamped = l.cwiseMax(-h).cwiseMin(h);
    const double ref = (l - clamped).norm() - r;
    const auto d = cw::distance(cw::ConvexShape::sphere(r), pose(c + R * l),
                                cw::ConvexShape::box(size), pose(c, R));
    EXPECT_NEAR(d.distance, ref, 1e-9) << l.transpose();
    expect_consistent(d);
    EXPECT_LT((d.p_b - (c + R * clamped)).norm(), 1e-7);
  }
  // Sphere centre inside the box near a face (shallow penetration): signed, exact on faces.
  const Vector3d l(0.05, 0.1, h.z() - 0.02);
  const auto d = cw::distance(cw::ConvexShape::sphere(r), pose(c + R * l),
                              cw::ConvexShape::box(size), pose(c, R));
  EXPECT_TRUE(d.valid);
  EXPECT_NEAR(d.distance, -0.02 - r, 1e-9);
  EXPECT_LT((d.normal - R.col(2)).norm(), 1e-9);
}

TEST(ConvexDistance, BoxBoxFaceEdgeVertexCases) {
  const auto cube = cw::ConvexShape::box(Vector3d::Ones());
  const double g = 0.137;
  // Face-face: B turned about x keeps its x extent.
  {
    const auto d =
        cw::distance(cube, pose(Vector3d(1.0 + g, 0.2, 0.1), rot(0.4, Vector3d::UnitX())), cube,
                     pose(Vector3d::Zero()));
    EXPECT_NEAR(d.distance, g, 1e-9);
    expect_consistent(d);
    EXPECT_LT((d.normal - Vector3d::UnitX()).norm(), 1e-9);
  }
  // Edge-edge, crossed: A turned 45° about x (top edge along x at √2/2), B 45° about y (bottom
  // edge along y at −√2/2).
  {
    const double s = std::sqrt(2.0);
    const auto d = cw::distance(cube, pose(Vector3d(0, 0, s + g), rot(M_PI / 4, Vector3d::UnitY())),
                                cube, pose(Vector3d::Zero(), rot(M_PI / 4, Vector3d::UnitX())));
    EXPECT_NEAR(d.distance, g, 1e-9);
    expect_consistent(d);
    EXPECT_LT((d.p_b - Vector3d(0, 0, s / 2)).norm(), 1e-7);
  }
  // Vertex-face: B's vertex (1,1,1)/2 turned to point straight down onto A's top face.
  {
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Vector3d(1, 1, 1), -Vector3d::UnitZ())
            .toRotationMatrix();
    const auto d = cw::distance(cube, pose(Vector3d(0.1, -0.2, 0.5 + std::sqrt(3.0) / 2 + g), R),
                                cube, pose(Vector3d::Zero()));
    EXPECT_NEAR(d.distance, g, 1e-9);
    expect_consistent(d);
    EXPECT_LT((d.p_a - Vector3d(0.1, -0.2, 0.5 + g)).norm(), 1e-7);
  }
}

TEST(ConvexDistance, RandomBoxPairsAgreeWithAFeatureByFeatureDistance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int separated = 0;
  for (int k = 0; k < 100; ++k) {
    const Vector3d sa = Vector3d(0.2, 0.2, 0.2) + 0.3 * Vector3d(u(rng), u(rng), u(rng)).cwiseAbs();
    const Vector3d sb = Vector3d(0.1, 0.1, 0.1) + 0.3 * Vector3d(u(rng), u(rng), u(rng)).cwiseAbs();
    const Eigen::Matrix3d Ra = rot(3.0 * u(rng), Vector3d(u(rng), u(rng), u(rng)));
    const Eigen::Matrix3d Rb = rot(3.0 * u(rng), Vector3d(u(rng), u(rng), u(rng)));
    const Vector3d ca(u(rng), u(rng), u(rng)), cb = Vector3d::Zero();
    const auto d = cw::distance(cw::ConvexShape::box(sa), pose(ca, Ra), cw::ConvexShape::box(sb),
                                pose(cb, Rb));
    const double ref = box_box_by_features(pose(ca, Ra), 0.5 * sa, pose(cb, Rb), 0.5 * sb);
    if (ref < 1e-6) continue;  // overlapping: 0 here, a shrunk-core estimate in GJK
    ++separated;
    EXPECT_NEAR(d.distance, ref, 1e-8) << k;
    expect_consistent(d, 1e-8);
    // Warm start from any direction (here a random one) converges to the same distance.
    const Vector3d guess = Vector3d(u(rng), u(rng), u(rng)).normalized();
    EXPECT_NEAR(cw::distance(cw::ConvexShape::box(sa), pose(ca, Ra), cw::ConvexShape::box(sb),
                             pose(cb, Rb), &guess)
                    .distance,
                ref, 1e-8);
    // Early stop: beyond a threshold below the distance, a lower bound above the threshold and
    // at most the distance; below it, the exact distance.
    const auto far = cw::distance(cw::ConvexShape::box(sa), pose(ca, Ra), cw::ConvexShape::box(sb),
                                  pose(cb, Rb), nullptr, 0.5 * ref);
    if (!far.exact) {
      EXPECT_GT(far.distance, 0.5 * ref);
      EXPECT_LE(far.distance, ref + 1e-12);
    } else {
      EXPECT_NEAR(far.distance, ref, 1e-8);
    }
    EXPECT_NEAR(cw::distance(cw::ConvexShape::box(sa), pose(ca, Ra), cw::ConvexShape::box(sb),
                             pose(cb, Rb), nullptr, 2.0 * ref)
                    .distance,
                ref, 1e-8);
    // The witnesses lie on the boxes' surfaces.
    EXPECT_LT(point_box(pose(ca, Ra), 0.5 * sa, d.p_a), 1e-8);
    EXPECT_LT(point_box(pose(cb, Rb), 0.5 * sb, d.p_b), 1e-8);
  }
  EXPECT_GT(separated, 50);
}

TEST(ConvexDistance, CylinderSideCapRimAndCapsules) {
  const double r = 0.06, L = 0.3;
  const auto cyl = cw::ConvexShape::cylinder(r, L);
  const Eigen::Matrix3d R = rot(0.9, Vector3d(0.3, -1, 0.2));
  const Vector3d c(0.1, 0.2, -0.3);
  const double rs = 0.04;
  // Sphere centres in the cylinder frame: side, cap, rim regions.
  struct Case {
    Vector3d l;
    double ref;
  };
  const std::vector<Case> cases = {
      {{0.2, 0.1, 0.05}, std::hypot(0.2, 0.1) - r - rs},
      {{0.02, -0.03, L / 2 + 0.1}, 0.1 - rs},
      {{0.15, -0.1, -L / 2 - 0.08}, std::hypot(std::hypot(0.15, -0.1) - r, 0.08) - rs},
  };
  for (const auto& k : cases) {
    const auto d = cw::distance(cw::ConvexShape::sphere(rs), pose(c + R * k.l), cyl, pose(c, R));
    EXPECT_NEAR(d.distance, k.ref, 1e-8) << k.l.transpose();
    expect_consistent(d);
  }
  // Two parallel cylinders side by side (thigh against thigh): axis distance minus radii.
  {
    const auto d = cw::distance(cyl, pose(Vector3d(0.01, 0.18, 0.05)),
                                cw::ConvexShape::cylinder(0.05, 0.3), pose(Vector3d::Zero()));
    EXPECT_NEAR(d.distance, std::hypot(0.01, 0.18) - 0.06 - 0.05, 1e-8);
  }
  // Capsules on skew lines: segment-segment distance (closed form for perpendicular axes at
  // offset h when both closest points are interior) minus the radii.
  {
    const double h = 0.25;
    const auto a = cw::ConvexShape::capsule(0.03, 0.4), b = cw::ConvexShape::capsule(0.05, 0.6);
    const auto d = cw::distance(a, pose(Vector3d(0.05, 0.0, h), rot(M_PI / 2, Vector3d::UnitY())),
                                b, pose(Vector3d(0.0, 0.1, 0.0), rot(M_PI / 2, Vector3d::UnitX())));
    EXPECT_NEAR(d.distance, h - 0.08, 1e-9);
    expect_consistent(d);
  }
}

TEST(ConvexDistance, HalfSpaceIsTheLowestSupportPoint) {
  const Vector3d n = Vector3d(0.1, -0.2, 1.0).normalized(), p(0.0, 0.0, 0.05);
  const Eigen::Matrix3d R = rot(0.5, Vector3d(1, 1, 0));
  const Vector3d c(0.2, 0.1, 0.4), size(0.24, 0.14, 0.05);
  const auto d = cw::distance_to_halfspace(cw::ConvexShape::box(size), pose(c, R), p, n);
  double lowest = std::numeric_limits<double>::infinity();  // brute force over the 8 vertices
  for (int v = 0; v < 8; ++v) {
    const Vector3d s((v & 1) ? 1 : -1, (v & 2) ? 1 : -1, (v & 4) ? 1 : -1);
    lowest = std::min(lowest, n.dot(c + R * s.cwiseProduct(0.5 * size) - p));
  }
  EXPECT_NEAR(d.distance, lowest, 1e-12);
  expect_consistent(d);
  // Penetrating: still signed.
  const auto e = cw::distance_to_halfspace(cw::ConvexShape::sphere(0.1), pose(Vector3d(0, 0, 0.02)),
                                           Vector3d::Zero(), Vector3d::UnitZ());
  EXPECT_NEAR(e.distance, -0.08, 1e-12);
}

namespace {

const cm::RobotDescription& mistral() {
  static const cm::RobotDescription r =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  return r;
}

// Mistral with extra pairs: the hand boxes and forearm cylinders against a tilted plane and a
// box, and arm-torso / leg-leg self pairs, so that every shape kind meets every other.
cm::RobotDescription test_robot() {
  cm::RobotDescription r = mistral();
  r.collisions.self = {{"l_hand", "chest"},  {"l_forearm", "pelvis"},
                       {"l_shin", "r_shin"}, {"l_foot", "r_foot"},
                       {"r_hand", "l_hand"}, {"l_shoulder_link", "r_hand"}};
  r.collisions.environment = {"l_hand", "r_forearm", "l_ankle_link"};
  return r;
}

cs::Scene test_scene() {
  cs::Scene s;
  cs::Terrain plane;
  plane.name = "tilted";
  plane.kind = cs::TerrainKind::Plane;
  plane.pose.position = Vector3d(0, 0, 0.2);
  plane.pose.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Vector3d(1, 1, 0).normalized()));
  cs::Terrain box;
  box.name = "block";
  box.kind = cs::TerrainKind::Box;
  box.pose.position = Vector3d(0.3, 0.1, 0.6);
  box.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vector3d::UnitZ()));
  box.size = Vector3d(0.3, 0.2, 0.1);
  s.terrain = {plane, box};
  return s;
}

Eigen::VectorXd random_state(const cm::Model& m, std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  Eigen::VectorXd x(m.nv);
  for (int i = 0; i < m.nv; ++i) x(i) = n(rng);
  return x;
}

}  // namespace

TEST(CollisionDampers, DistanceJacobianMatchesFiniteDifferences) {
  const cm::RobotDescription r = test_robot();
  const cm::Model& m = r.model;
  cw::CollisionDampers col(m, r, cw::DamperSettings{});
  col.set_environment(test_scene(), {});
  ASSERT_EQ(col.pairs().size(), 6u + 3u * 2u);
  cm::Data data(m), fd(m);
  std::mt19937 rng(3);
  Eigen::RowVectorXd Jd(m.nv);
  Eigen::VectorXd qp(m.nq), qm(m.nq);
  int checked = 0;
  for (int trial = 0; trial < 6; ++trial) {
    Eigen::VectorXd q = r.q_half_sitting;
    q.tail(m.nj) += 0.4 * random_state(m, rng, 1.0).tail(m.nj);
    q.tail(m.nj) = q.tail(m.nj).cwiseMax(m.q_lower).cwiseMin(m.q_upper);
    const Eigen::VectorXd v = random_state(m, rng, 0.5);
    cm::computeAllTerms(m, data, q, v);
    for (int i = 0; i < static_cast<int>(col.pairs().size()); ++i) {
      const cw::Distance d = col.pair_distance(data, i);
      if (!d.valid || d.distance < 1e-3) continue;  // FD needs a smooth, separated pair
      col.distance_jacobian(data, i, d, Jd);
      // GJK's 1e-10 m accuracy sets the step: noise 1e-10/h against truncation O(h²).
      const double h = 1e-4;
      // Directional derivatives along each unit dof and along v.
      for (int k = -1; k < m.nv; ++k) {
        Eigen::VectorXd dir = k < 0 ? v : Eigen::VectorXd::Unit(m.nv, k);
        cm::integrate(m, q, dir, h, qp);
        cm::integrate(m, q, dir, -h, qm);
        cm::computeAllTerms(m, fd, qp, v);
        const double dp = col.pair_distance(fd, i).distance;
        cm::computeAllTerms(m, fd, qm, v);
        const double dm = col.pair_distance(fd, i).distance;
        EXPECT_NEAR(Jd.dot(dir), (dp - dm) / (2 * h), 2e-5 * (1.0 + dir.norm()))
            << col.pair_name(i) << " dof " << k;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(CollisionDampers, DistanceAccelerationMatchesFiniteDifferencesForAVertexOnAPlane) {
  // A hand box's lowest vertex against a plane is a fixed material point with a fixed normal,
  // so d̈ = J_d q̈ + J̇_d v exactly; compare with the central difference of ḋ(t) = J_d(q(t)) v(t)
  // along q(t) = q ⊕ (v t + ½ a t²) (integrated in two steps), v(t) = v + a t.
  const cm::RobotDescription r = test_robot();
  const cm::Model& m = r.model;
  cw::CollisionDampers col(m, r, cw::DamperSettings{});
  col.set_environment(test_scene(), {});
  int pair = -1;
  for (int i = 0; i < static_cast<int>(col.pairs().size()); ++i)
    if (col.pair_name(i) == "l_hand-tilted") pair = i;
  ASSERT_GE(pair, 0);
  cm::Data data(m);
  std::mt19937 rng(11);
  Eigen::RowVectorXd Jd(m.nv);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q = r.q_half_sitting;
    q.tail(m.nj) += 0.3 * random_state(m, rng, 1.0).tail(m.nj);
    const Eigen::VectorXd v = random_state(m, rng, 0.7), a = random_state(m, rng, 2.0);
    cm::computeAllTerms(m, data, q, v);
    const cw::Distance d0 = col.pair_distance(data, pair);
    col.distance_jacobian(data, pair, d0, Jd);
    const double ddd = Jd.dot(a) + col.distance_bias(data, pair, d0);
    auto ddot_at = [&](double t) {
      // q(t) to second order: exact enough for a central difference of ḋ with h = 1e-5.
      Eigen::VectorXd qt(m.nq);
      cm::integrate(m, q, v + 0.5 * a * t, t, qt);
      const Eigen::VectorXd vt = v + a * t;
      cm::Data dt(m);
      cm::computeAllTerms(m, dt, qt, vt);
      const cw::Distance dd = col.pair_distance(dt, pair);
      Eigen::RowVectorXd J(m.nv);
      col.distance_jacobian(dt, pair, dd, J);
      return J.dot(vt);
    };
    const double h = 1e-5;
    EXPECT_NEAR(ddd, (ddot_at(h) - ddot_at(-h)) / (2 * h), 1e-4 * (1.0 + std::abs(ddd)));
  }
}

TEST(CollisionDampers, RowsRealiseTheDamperBound) {
  // Left hand driven at the chest: the row must say ḋ + dt d̈ ≥ −ξ (d − d_s)/(d_i − d_s).
  cm::RobotDescription r = mistral();
  r.collisions.self = {{"l_hand", "chest"}};
  r.collisions.environment.clear();
  const cm::Model& m = r.model;
  cw::DamperSettings s;
  cw::CollisionDampers col(m, r, s);
  col.set_environment(cs::Scene{}, {});
  cm::Data data(m);
  Eigen::VectorXd q = r.q_half_sitting;
  // Shoulder pitched forward, yawed inwards, elbow bent: search the arm posture (within the
  // limits) that brings the hand 2-4 cm from the chest.
  Eigen::VectorXd v = Eigen::VectorXd::Zero(m.nv);
  double d0 = 1.0;
  for (double pitch = -1.5; pitch <= -0.3 && !(d0 < 0.04 && d0 > 0.02); pitch += 0.05)
    for (double elbow = -2.2; elbow <= -0.5 && !(d0 < 0.04 && d0 > 0.02); elbow += 0.05) {
      q(7 + m.jointId("l_shoulder_pitch")) = pitch;
      q(7 + m.jointId("l_shoulder_yaw")) = -0.8;
      q(7 + m.jointId("l_elbow")) = elbow;
      cm::computeAllTerms(m, data, q, v);
      d0 = col.pair_distance(data, 0).distance;
    }
  ASSERT_LT(d0, s.collision_interval) << "posture does not bring the hand near the chest: " << d0;
  ASSERT_GT(d0, s.collision_safety);
  // Moving towards the chest slowly: nominal gain, the row is J_d q̈ ≥ (−ξ(d−ds)/(di−ds) − ḋ)/dt −
  // J̇_d v.
  Eigen::RowVectorXd Jd(m.nv);
  col.distance_jacobian(data, 0, col.pair_distance(data, 0), Jd);
  v.setZero();
  v(6 + m.jointId("l_shoulder_roll")) = 1.0;
  const double gain = Jd.dot(v);
  v *= -0.01 / gain;  // ḋ = −1 cm/s
  cm::computeAllTerms(m, data, q, v);
  const double dt = 1e-3;
  ASSERT_EQ(col.update(data, v, dt), 1);
  const auto& p = col.pairs()[0];
  const double ddot = col.J().row(0).dot(v);
  EXPECT_NEAR(ddot, -0.01, 1e-4);
  const double bound = s.collision_damping * (p.last.distance - s.collision_safety) /
                       (s.collision_interval - s.collision_safety);
  const double bias = col.distance_bias(data, 0, p.last);
  EXPECT_NEAR(col.lower()(0), (-bound - ddot) / dt - bias, 1e-9);
  EXPECT_DOUBLE_EQ(p.xi, s.collision_damping);
  // Approaching fast (5 m/s): the gain is raised so that the current speed is the bound (a
  // feasible row: q̈ = 0 satisfies it up to the bias).
  v *= 500.0;  // 5 m/s
  cw::CollisionDampers fast(m, r, s);
  fast.set_environment(cs::Scene{}, {});
  cm::computeAllTerms(m, data, q, v);
  ASSERT_EQ(fast.update(data, v, dt), 1);
  EXPECT_GT(fast.pairs()[0].xi, s.collision_damping);
  EXPECT_NEAR(fast.lower()(0), -fast.distance_bias(data, 0, fast.pairs()[0].last), 1e-9);
  // Switched off: no row at the same state.
  fast.set_enabled(false);
  EXPECT_EQ(fast.update(data, v, dt), 0);
  // Far away (half-sitting): no row, and the bounding spheres skip the narrow phase.
  cm::computeAllTerms(m, data, r.q_half_sitting, Eigen::VectorXd::Zero(m.nv));
  EXPECT_EQ(col.update(data, Eigen::VectorXd::Zero(m.nv), dt), 0);
  EXPECT_EQ(col.pairs()[0].xi, -1.0);
}

TEST(CollisionDampers, EnvironmentPairsSkipPlannedContacts) {
  cm::RobotDescription r = mistral();
  r.collisions.self.clear();
  r.collisions.environment = {"l_foot", "l_hand", "l_forearm"};
  const cs::Scene scene = cs::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/corniche.yaml");
  cw::CollisionDampers col(r.model, r, cw::DamperSettings{});
  col.set_environment(scene, scene.stances);
  std::set<std::string> names;
  for (int i = 0; i < static_cast<int>(col.pairs().size()); ++i) names.insert(col.pair_name(i));
  // The left sole stands on start_floor, the ridge and end_floor; the left palm on the plank.
  EXPECT_FALSE(names.count("l_foot-start_floor"));
  EXPECT_FALSE(names.count("l_foot-ridge"));
  EXPECT_FALSE(names.count("l_hand-plank"));
  EXPECT_TRUE(names.count("l_foot-plank"));
  EXPECT_TRUE(names.count("l_hand-ridge"));
  EXPECT_TRUE(names.count("l_forearm-plank"));  // the case that bit us: the forearm on the edge
  EXPECT_TRUE(names.count("l_forearm-pit"));
}

TEST(CollisionDampers, MistralPairsAreClearInHalfSitting) {
  // The configured pairs must leave the robot free at rest: every pair beyond the damper
  // interval in half-sitting, so that standing writes no row.
  const cm::RobotDescription& r = mistral();
  EXPECT_EQ(r.collisions.self.size(), 9u);
  EXPECT_EQ(r.collisions.environment, (std::vector<std::string>{"l_forearm", "r_forearm"}));
  const cs::Scene scene = cs::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/corniche.yaml");
  cw::CollisionDampers col(r.model, r, cw::DamperSettings{});
  col.set_environment(scene, scene.stances);
  cm::Data data(r.model);
  cm::computeAllTerms(r.model, data, r.q_half_sitting, Eigen::VectorXd::Zero(r.model.nv));
  for (int i = 0; i < static_cast<int>(col.pairs().size()); ++i) {
    const cw::Distance d = col.pair_distance(data, i);
    EXPECT_TRUE(d.valid) << col.pair_name(i);
    EXPECT_GT(d.distance, cw::DamperSettings{}.collision_interval) << col.pair_name(i);
  }
}

namespace {

// Writes a copy of mistral.yaml with its collisions section replaced; returns the path.
std::string description_with(const std::string& collisions, const std::string& name) {
  std::ifstream in(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = text.substr(0, text.find("\ncollisions:")) + "\n" + collisions + "\n";
  const std::filesystem::path d = std::filesystem::path(::testing::TempDir()) /
                                  ("corniche_collision_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  const std::string dir = d.lexically_normal().string();
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << text;
  std::ifstream urdf(CORNICHE_SOURCE_DIR "/assets/robots/mistral.urdf");
  std::ofstream(dir + "/mistral.urdf") << urdf.rdbuf();
  return path;
}

std::string load_error(const std::string& path) {
  try {
    cm::loadRobotDescription(path);
  } catch (const cm::RobotDescriptionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CollisionDescription, BadEntriesNameTheFileAndTheKey) {
  const std::string unknown = description_with(
      "collisions:\n  self:\n    - {a: l_hand, b: chest}\n    - {a: l_hnad, b: chest}", "c1");
  EXPECT_NE(
      load_error(unknown).find(unknown + ": key 'collisions.self[1].a': unknown link 'l_hnad'"),
      std::string::npos)
      << load_error(unknown);
  const std::string bare = description_with("collisions:\n  environment: [l_sole]", "c2");
  EXPECT_NE(load_error(bare).find("key 'collisions.environment[0]': link 'l_sole' has no "
                                  "box/cylinder/sphere collision geometry"),
            std::string::npos)
      << load_error(bare);
  const std::string self = description_with("collisions:\n  self: [{a: chest, b: chest}]", "c3");
  EXPECT_NE(load_error(self).find("collisions.self[0]': a link cannot collide with itself"),
            std::string::npos);
  const std::string key = description_with("collisions:\n  selfs: []", "c4");
  EXPECT_NE(load_error(key).find("collisions.selfs': unknown key"), std::string::npos);
  const std::string ok = description_with("collisions:\n  self: [{a: l_hand, b: chest}]", "c5");
  EXPECT_EQ(load_error(ok), "");
  EXPECT_EQ(cm::loadRobotDescription(ok).collisions.self.size(), 1u);
}
