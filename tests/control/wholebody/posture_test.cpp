// The posture generator on Mistral, checked independently of its own QP: the returned posture's
// forward kinematics puts every contact frame on its target, the joint limits hold, and static
// equilibrium is verified by a separate non-negative least-squares feasibility problem
// (Lawson–Hanson, written here) over 8-edge friction pyramids at the polygon corners — not the
// generator's 4-edge cones on a shrunk polygon. Also the corniche scene's hand stances (chained
// as the controller does), the heading of a turned stance, and the report of an unreachable hand.
#include "control/wholebody/posture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "control/model/center_of_mass.hpp"
#include "control/model/kinematics.hpp"
#include "control/scene/parse.hpp"
#include "control/stance/from_scene.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;
namespace cst = corniche::stance;

namespace {

const cm::RobotDescription& mistral() {
  static const cm::RobotDescription r =
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  return r;
}

// True if p is inside the convex hull of pts (brute-force hull edges; tiny and independent).
bool inside_hull(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p, double margin) {
  const int n = static_cast<int>(pts.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const Eigen::Vector2d e = pts[j] - pts[i];
      if (e.norm() < 1e-9) continue;
      bool hull_edge = true;
      for (int k = 0; k < n && hull_edge; ++k) {
        const Eigen::Vector2d w = pts[k] - pts[i];
        if (e.x() * w.y() - e.y() * w.x() < -1e-9) hull_edge = false;
      }
      if (!hull_edge) continue;
      const Eigen::Vector2d w = p - pts[i];
      if ((e.x() * w.y() - e.y() * w.x()) / e.norm() < margin) return false;
    }
  return true;
}

// Lawson–Hanson non-negative least squares: min ‖A x − b‖ s.t. x ≥ 0. Returns the residual norm.
double nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  const int n = static_cast<int>(A.cols());
  x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(static_cast<std::size_t>(n), false);
  for (int outer = 0; outer < 3 * n; ++outer) {
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    int t = -1;
    double best = 1e-10 * (1.0 + b.norm());
    for (int j = 0; j < n; ++j)
      if (!passive[static_cast<std::size_t>(j)] && w(j) > best) best = w(j), t = j;
    if (t < 0) break;
    passive[static_cast<std::size_t>(t)] = true;
    for (int inner = 0; inner < 3 * n; ++inner) {
      std::vector<int> P;
      for (int j = 0; j < n; ++j)
        if (passive[static_cast<std::size_t>(j)]) P.push_back(j);
      Eigen::MatrixXd Ap(A.rows(), static_cast<int>(P.size()));
      for (std::size_t k = 0; k < P.size(); ++k) Ap.col(static_cast<int>(k)) = A.col(P[k]);
      const Eigen::VectorXd zp = Ap.colPivHouseholderQr().solve(b);
      if (zp.minCoeff() > 0.0) {
        x.setZero();
        for (std::size_t k = 0; k < P.size(); ++k) x(P[k]) = zp(static_cast<int>(k));
        break;
      }
      double alpha = 1.0;
      for (std::size_t k = 0; k < P.size(); ++k)
        if (zp(static_cast<int>(k)) <= 0.0)
          alpha = std::min(alpha, x(P[k]) / (x(P[k]) - zp(static_cast<int>(k))));
      for (std::size_t k = 0; k < P.size(); ++k)
        x(P[k]) += alpha * (zp(static_cast<int>(k)) - x(P[k]));
      for (std::size_t k = 0; k < P.size(); ++k)
        if (x(P[k]) <= 1e-12) passive[static_cast<std::size_t>(P[k])] = false, x(P[k]) = 0.0;
    }
  }
  return (A * x - b).norm();
}

// Residual of static equilibrium at posture q: the smallest ‖Σ wrenches + gravity wrench‖ with
// point forces at the (unshrunk) polygon corners of the supporting contacts, each in an 8-edge
// pyramid inscribed in its friction cone (a subset of the real cone: zero means stable). Contact
// poses are those of the robot's surface frames at q (forward kinematics), not the targets.
double equilibrium_residual(const cm::RobotDescription& robot,
                            const std::vector<cw::PostureContact>& contacts,
                            const Eigen::VectorXd& q) {
  const cm::Model& m = robot.model;
  cm::Data d(m);
  const Eigen::Vector3d c = cm::centerOfMass(m, d, q);
  cm::forwardKinematics(m, d, q);
  cm::updateFramePlacements(m, d);
  std::vector<Eigen::Matrix<double, 6, 1>> cols;
  for (const auto& pc : contacts) {
    if (!pc.supports) continue;
    const auto& s = robot.contacts[static_cast<std::size_t>(pc.surface)];
    const cm::SE3& X = d.X_world_frame[static_cast<std::size_t>(s.frame_id)];
    const double mu = pc.friction;
    for (const auto& v : s.vertices) {
      const Eigen::Vector3d p = X.act(Eigen::Vector3d(v.x(), v.y(), 0.0));
      for (int k = 0; k < 8; ++k) {
        const double a = k * M_PI / 4.0;
        // Inscribed pyramid: the edge directions lie on the cone surface.
        const Eigen::Vector3d f_local(mu * std::cos(a), mu * std::sin(a), 1.0);
        const Eigen::Vector3d f = X.R * f_local.normalized();
        Eigen::Matrix<double, 6, 1> w;
        w << f, p.cross(f);
        cols.push_back(w);
      }
    }
  }
  Eigen::MatrixXd A(6, static_cast<int>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) A.col(static_cast<int>(k)) = cols[k];
  const Eigen::Vector3d mg = m.total_mass * m.gravity;
  Eigen::VectorXd b(6);
  b << -mg, -c.cross(mg);
  Eigen::VectorXd x;
  return nnls(A, b, x) / mg.norm();
}

// Every placement, limit and equilibrium check of a returned posture.
void expect_valid(const cm::RobotDescription& robot,
                  const std::vector<cw::PostureContact>& contacts, const cw::PostureResult& r,
                  const std::string& what) {
  const cm::Model& m = robot.model;
  ASSERT_TRUE(r.ok) << what << ": " << r.message;
  cm::Data d(m);
  cm::forwardKinematics(m, d, r.q);
  cm::updateFramePlacements(m, d);
  for (const auto& c : contacts) {
    const auto& s = robot.contacts[static_cast<std::size_t>(c.surface)];
    const cm::SE3& X = d.X_world_frame[static_cast<std::size_t>(s.frame_id)];
    EXPECT_LT((X.p - c.X_world_contact.p).norm(), 1e-5) << what << " " << s.name;
    EXPECT_LT((X.R - c.X_world_contact.R).norm(), 1e-5) << what << " " << s.name;
  }
  for (int j = 0; j < m.nj; ++j) {
    EXPECT_GE(r.q(7 + j), m.q_lower(j) - 1e-9) << what << " joint " << j;
    EXPECT_LE(r.q(7 + j), m.q_upper(j) + 1e-9) << what << " joint " << j;
  }
  EXPECT_NEAR(r.q.segment<4>(3).norm(), 1.0, 1e-9) << what;
  EXPECT_LT(equilibrium_residual(robot, contacts, r.q), 1e-6) << what;
  EXPECT_LT((cm::centerOfMass(m, d, r.q) - r.com).norm(), 1e-9) << what;
}

cm::SE3 flat(double x, double y, double yaw) {
  cm::SE3 X;
  X.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.p = Eigen::Vector3d(x, y, 0.0);
  return X;
}

}  // namespace

// The independent equilibrium check itself: half-sitting on both feet is stable, the same
// posture with only a far-away sole under it is not.
TEST(Posture, EquilibriumCheckSeparatesStableFromUnstable) {
  const auto& robot = mistral();
  cm::Data d(robot.model);
  cm::forwardKinematics(robot.model, d, robot.q_half_sitting);
  cm::updateFramePlacements(robot.model, d);
  std::vector<cw::PostureContact> both(2);
  for (int k = 0; k < 2; ++k) both[static_cast<std::size_t>(k)].surface = k;
  EXPECT_LT(equilibrium_residual(robot, both, robot.q_half_sitting), 1e-9);
  // One foot only: the CoM (y ≈ 0) is 0.09 m from the sole centre, outside its 0.07 half width.
  std::vector<cw::PostureContact> left(1);
  left[0].surface = 0;
  EXPECT_GT(equilibrium_residual(robot, left, robot.q_half_sitting), 1e-3);
}

TEST(Posture, StepStanceHasSolesOnTargetsAndCoMOverSupport) {
  const auto& robot = mistral();
  std::vector<cw::PostureContact> contacts(2);
  contacts[0].surface = 0;
  contacts[0].X_world_contact = flat(0.25, 0.1, 0.1);  // left foot one step ahead, turned
  contacts[1].surface = 1;
  contacts[1].X_world_contact = flat(0.0, -0.1, 0.0);
  const auto r =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting);
  expect_valid(robot, contacts, r, "step");
  cm::Data d(robot.model);
  cm::forwardKinematics(robot.model, d, r.q);
  cm::updateFramePlacements(robot.model, d);
  std::vector<Eigen::Vector2d> pts;
  for (const auto& c : contacts) {
    const auto& s = robot.contacts[static_cast<std::size_t>(c.surface)];
    for (const auto& v : s.vertices)
      pts.push_back(d.X_world_frame[static_cast<std::size_t>(s.frame_id)].act(v).head<2>());
  }
  EXPECT_TRUE(inside_hull(pts, r.com.head<2>(), 0.01)) << r.com.transpose();
}

// A single support: the CoM must be brought over the one sole.
TEST(Posture, SingleSupportPutsCoMOverTheSole) {
  const auto& robot = mistral();
  const cm::Model& m = robot.model;
  cm::Data d(m);
  cm::forwardKinematics(m, d, robot.q_half_sitting);
  cm::updateFramePlacements(m, d);
  std::vector<cw::PostureContact> contacts(1);
  contacts[0].surface = 1;
  contacts[0].X_world_contact =
      d.X_world_frame[static_cast<std::size_t>(robot.contacts[1].frame_id)];
  const auto r =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting);
  expect_valid(robot, contacts, r, "single support");
  cm::forwardKinematics(m, d, r.q);
  cm::updateFramePlacements(m, d);
  const auto& s = robot.contacts[1];
  std::vector<Eigen::Vector2d> pts;
  for (const auto& v : s.vertices)
    pts.push_back(d.X_world_frame[static_cast<std::size_t>(s.frame_id)].act(v).head<2>());
  EXPECT_TRUE(inside_hull(pts, r.com.head<2>(), 0.005)) << r.com.transpose();
}

// Feet turned by 90° (the carry scene's start): the pelvis faces the feet, upright.
TEST(Posture, PelvisFacesTheFeetHeading) {
  const auto& robot = mistral();
  std::vector<cw::PostureContact> contacts(2);
  contacts[0].surface = 0;
  contacts[0].X_world_contact = flat(-0.09, 0.0, M_PI / 2);
  contacts[1].surface = 1;
  contacts[1].X_world_contact = flat(0.09, 0.0, M_PI / 2);
  Eigen::VectorXd q0 = robot.q_half_sitting;
  const auto r = cw::generate_posture(robot, contacts, {}, q0, robot.q_half_sitting);
  expect_valid(robot, contacts, r, "turned");
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(r.q(6), r.q(3), r.q(4), r.q(5)).normalized().toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), M_PI / 2, 0.05);
  EXPECT_GT(R(2, 2), std::cos(0.05));  // upright
}

// The corniche scene's stances, chained as the controller does (each posture starts from the
// previous one): both feet + left hand on the plank, one foot on the ridge + hand, feet in line on
// the ridge + hand. Each is placed, within limits and statically stable.
namespace {
void expect_corniche_postures(const cm::RobotDescription& robot) {
  const auto scene =
      corniche::scene::load_scene(CORNICHE_SOURCE_DIR "/assets/scenes/corniche.yaml");
  std::vector<cst::RobotSurface> surfaces;
  for (const auto& cs : robot.contacts) {
    cst::RobotSurface rs;
    rs.name = cs.name;
    rs.link = cs.frame;
    for (const auto& v : cs.vertices) rs.polygon.push_back(v.head<2>());
    rs.friction = cs.friction;
    surfaces.push_back(rs);
  }
  const auto st = cst::stances_from_scene(scene, surfaces);
  Eigen::VectorXd q = robot.q_half_sitting;
  q.head<3>() = scene.robot.base.position;
  int with_hand = 0, hand_and_one_foot_on_ridge = 0;
  // Up to the first hand moves on the ridge (0.13 m shuffle steps, generate.py): every kind of
  // stance of the crossing appears.
  const std::size_t n = std::min<std::size_t>(st.size(), 44);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<cw::PostureContact> pc;
    bool hand = false;
    int ridge_feet = 0;
    for (const auto& c : st[i].contacts) {
      cw::PostureContact p;
      for (std::size_t j = 0; j < robot.contacts.size(); ++j)
        if (robot.contacts[j].name == c.robot_surface) p.surface = static_cast<int>(j);
      p.X_world_contact = cm::SE3{c.pose.linear(), c.pose.translation()};
      p.friction = c.friction;
      pc.push_back(p);
      hand = hand || c.robot_surface == "left_hand";
      ridge_feet += c.environment_surface == "ridge" ? 1 : 0;
    }
    const auto r = cw::generate_posture(robot, pc, {}, q, robot.q_half_sitting);
    expect_valid(robot, pc, r, robot.name + " corniche stance " + std::to_string(i));
    if (!r.ok) return;
    q = r.q;
    with_hand += hand ? 1 : 0;
    hand_and_one_foot_on_ridge += hand && ridge_feet == 1 && pc.size() == 2 ? 1 : 0;
  }
  EXPECT_GE(with_hand, 8);
  EXPECT_GE(hand_and_one_foot_on_ridge, 1);
}
}  // namespace

TEST(Posture, CornicheHandStancesAreStaticallyStable) {
  expect_corniche_postures(mistral());
}

// The same stances on JVRC-1 (its description names the same four surfaces).
TEST(Posture, CornicheHandStancesOnJvrc1) {
  const std::string urdf = CORNICHE_SHARED_DIR "/robots/jvrc1/urdf/jvrc1.urdf";
  if (!std::ifstream(urdf).good()) GTEST_SKIP() << "JVRC-1 not found: " << urdf;
  expect_corniche_postures(
      cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/tests/control/model/data/jvrc1.yaml"));
}

// A hand target 1 m above Mistral's reach: not ok, the message names the hand, the residual is
// the returned posture's actual distance (recomputed by forward kinematics) and is large.
TEST(Posture, UnreachableHandIsNamedWithItsDistance) {
  const auto& robot = mistral();
  const cm::Model& m = robot.model;
  std::vector<cw::PostureContact> contacts(3);
  contacts[0].surface = 0;
  contacts[0].X_world_contact = flat(0.02, 0.09, 0.0);
  contacts[1].surface = 1;
  contacts[1].X_world_contact = flat(0.02, -0.09, 0.0);
  contacts[2].surface = 2;
  contacts[2].X_world_contact = flat(0.3, 0.3, 0.0);
  contacts[2].X_world_contact.p.z() = 2.6;  // shoulder ≤ 1.2 m up, arm 0.52 m: ≥ 0.8 m short
  const auto r =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.worst_contact, 2);
  EXPECT_NE(r.message.find("left_hand"), std::string::npos) << r.message;
  ASSERT_EQ(r.residuals.size(), 3u);
  cm::Data d(m);
  cm::forwardKinematics(m, d, r.q);
  cm::updateFramePlacements(m, d);
  const Eigen::Vector3d palm =
      d.X_world_frame[static_cast<std::size_t>(robot.contacts[2].frame_id)].p;
  EXPECT_NEAR(r.residuals[2].position, (palm - contacts[2].X_world_contact.p).norm(), 1e-9);
  EXPECT_GT(r.residuals[2].position, 0.6);
  // The feet (weighted first in the reach phase) stay near their targets.
  EXPECT_LT(r.residuals[0].position, 0.05);
  EXPECT_LT(r.residuals[1].position, 0.05);
}

// Static torques against virtual work: τ_j = ∂V/∂q_j − f·∂p/∂q_j − n·∂θ/∂q_j by central
// differences of the CoM (V = −M g·c) and of the contact frames' placement, for a sole wrench
// with a moment, a hand load and a second wrench.
TEST(Posture, StaticTorquesMatchVirtualWork) {
  const auto& robot = mistral();
  const cm::Model& m = robot.model;
  cm::Data d(m);
  Eigen::VectorXd q = robot.q_half_sitting;
  for (int j = 0; j < m.nj; ++j) q(7 + j) += 0.05 * std::sin(1.3 * j);
  cm::forwardKinematics(m, d, q);
  cm::updateFramePlacements(m, d);
  std::vector<cw::PostureContact> contacts(2);
  std::vector<cm::Vector6d> w(2);
  for (int k = 0; k < 2; ++k) {
    contacts[k].surface = k == 0 ? 1 : 2;
    contacts[k].X_world_contact =
        d.X_world_frame[static_cast<std::size_t>(robot.contacts[contacts[k].surface].frame_id)];
  }
  w[0] << 12.0, -7.0, 310.0, 2.5, -3.0, 1.2;
  w[1] << 3.0, 4.0, 20.0, 0.0, 0.5, 0.0;
  contacts[1].load = Eigen::Vector3d(1.0, 0.0, -9.81);
  const Eigen::VectorXd tau = cw::static_torques(robot, q, contacts, w);
  ASSERT_EQ(tau.size(), m.nj);
  const double h = 1e-6;
  for (int j = 0; j < m.nj; ++j) {
    double ref = 0.0;
    Eigen::VectorXd qp = q, qm = q;
    qp(7 + j) += h;
    qm(7 + j) -= h;
    cm::centerOfMass(m, d, qp);
    const Eigen::Vector3d cp = d.com;
    cm::centerOfMass(m, d, qm);
    const Eigen::Vector3d cmi = d.com;
    ref -= m.total_mass * m.gravity.dot(cp - cmi) / (2 * h);
    for (int k = 0; k < 2; ++k) {
      const int f = robot.contacts[contacts[k].surface].frame_id;
      cm::forwardKinematics(m, d, qp);
      cm::updateFramePlacements(m, d);
      const cm::SE3 Xp = d.X_world_frame[static_cast<std::size_t>(f)];
      cm::forwardKinematics(m, d, qm);
      cm::updateFramePlacements(m, d);
      const cm::SE3 Xm = d.X_world_frame[static_cast<std::size_t>(f)];
      const Eigen::AngleAxisd dth(Xp.R * Xm.R.transpose());
      const Eigen::Vector3d force = w[k].head<3>() + contacts[k].load;
      ref -= force.dot(Xp.p - Xm.p) / (2 * h);
      ref -= w[k].tail<3>().dot(dth.angle() * dth.axis()) / (2 * h);
    }
    EXPECT_NEAR(tau(j), ref, 1e-5 * (1.0 + std::abs(ref))) << robot.model.bodies[j + 1].joint_name;
  }
}

// A torque limit below the free posture's: the single-support posture found within it, checked
// with the sole wrench that static equilibrium alone determines (weight and the hand's load
// about the sole point, from the posture's CoM) and static_torques.
TEST(Posture, SingleSupportWithinTorqueLimit) {
  const auto& robot = mistral();
  const cm::Model& m = robot.model;
  cm::Data d(m);
  cm::forwardKinematics(m, d, robot.q_half_sitting);
  cm::updateFramePlacements(m, d);
  std::vector<cw::PostureContact> contacts(2);
  contacts[0].surface = 1;
  contacts[0].X_world_contact =
      d.X_world_frame[static_cast<std::size_t>(robot.contacts[1].frame_id)];
  // The left palm placed ahead, carrying 1.5 kg (a hand load, no support).
  contacts[1].surface = 2;
  contacts[1].supports = false;
  contacts[1].X_world_contact =
      d.X_world_frame[static_cast<std::size_t>(robot.contacts[2].frame_id)];
  contacts[1].X_world_contact.p += Eigen::Vector3d(0.1, -0.05, 0.05);
  contacts[1].load = 1.5 * m.gravity;
  auto ratio = [&](const cw::PostureResult& r) {
    cm::centerOfMass(m, d, r.q);
    const Eigen::Vector3d p = contacts[0].X_world_contact.p, l = contacts[1].load;
    const Eigen::Vector3d mg = m.total_mass * m.gravity;
    cm::Vector6d w;
    w.head<3>() = -(mg + l);
    w.tail<3>() = -((d.com - p).cross(mg) + (contacts[1].X_world_contact.p - p).cross(l));
    const Eigen::VectorXd tau = cw::static_torques(robot, r.q, contacts, {w, cm::Vector6d::Zero()});
    return (tau.cwiseAbs().array() / m.tau_max.array()).maxCoeff();
  };
  cw::PostureSettings free;
  free.torque_ratio = 0.0;
  const auto r0 =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting, free);
  ASSERT_TRUE(r0.ok) << r0.message;
  EXPECT_FALSE(r0.torque_limited);
  EXPECT_NEAR(ratio(r0), r0.torque_ratio, 0.02);
  cw::PostureSettings lim;
  lim.torque_ratio = 0.8 * r0.torque_ratio;
  const auto r1 =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting, lim);
  ASSERT_TRUE(r1.ok) << r1.message;
  EXPECT_TRUE(r1.torque_limited);
  EXPECT_LE(ratio(r1), lim.torque_ratio + 0.01) << "free " << r0.torque_ratio;
  std::printf("free posture %.3f of tau_max, limited %.3f (limit %.3f)\n", r0.torque_ratio,
              ratio(r1), lim.torque_ratio);
}
