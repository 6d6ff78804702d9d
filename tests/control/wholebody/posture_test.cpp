// The posture generator on Mistral: the soles land on their target poses, joint limits hold,
// and static equilibrium holds (checked geometrically: the CoM projects inside the convex
// hull of the sole polygons on flat ground).
#include "control/wholebody/posture.hpp"

#include <gtest/gtest.h>

#include "control/model/center_of_mass.hpp"
#include "control/model/kinematics.hpp"

namespace cm = corniche::model;
namespace cw = corniche::wholebody;

namespace {

// True if p is inside the convex hull of pts (gift wrapping; tiny and independent).
bool inside_hull(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& p, double margin) {
  const int n = static_cast<int>(pts.size());
  // Every hull edge: p on the inner side. Brute force over all ordered pairs that are hull edges.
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

cm::SE3 flat(double x, double y, double yaw) {
  cm::SE3 X;
  X.R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.p = Eigen::Vector3d(x, y, 0.0);
  return X;
}

}  // namespace

TEST(Posture, StepStanceHasSolesOnTargetsAndCoMOverSupport) {
  const auto robot = cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
  const cm::Model& m = robot.model;
  std::vector<cw::PostureContact> contacts(2);
  contacts[0].surface = 0;
  contacts[0].X_world_contact = flat(0.25, 0.1, 0.1);  // left foot one step ahead, turned
  contacts[1].surface = 1;
  contacts[1].X_world_contact = flat(0.0, -0.1, 0.0);
  const auto r =
      cw::generate_posture(robot, contacts, {}, robot.q_half_sitting, robot.q_half_sitting);
  ASSERT_TRUE(r.ok) << r.message;
  cm::Data d(m);
  cm::forwardKinematics(m, d, r.q);
  cm::updateFramePlacements(m, d);
  std::vector<Eigen::Vector2d> pts;
  for (const auto& c : contacts) {
    const auto& s = robot.contacts[static_cast<std::size_t>(c.surface)];
    const cm::SE3& X = d.X_world_frame[static_cast<std::size_t>(s.frame_id)];
    EXPECT_LT((X.p - c.X_world_contact.p).norm(), 1e-6);
    EXPECT_LT((X.R - c.X_world_contact.R).norm(), 1e-6);
    for (const auto& v : s.vertices) pts.push_back(X.act(v).head<2>());
  }
  for (int j = 0; j < m.nj; ++j) {
    EXPECT_GE(r.q(7 + j), m.q_lower(j) - 1e-9);
    EXPECT_LE(r.q(7 + j), m.q_upper(j) + 1e-9);
  }
  const Eigen::Vector3d com = cm::centerOfMass(m, d, r.q);
  EXPECT_TRUE(inside_hull(pts, com.head<2>(), 0.01)) << com.transpose();
}

// A single support: the CoM must be brought over the one sole.
TEST(Posture, SingleSupportPutsCoMOverTheSole) {
  const auto robot = cm::loadRobotDescription(CORNICHE_SOURCE_DIR "/assets/robots/mistral.yaml");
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
  ASSERT_TRUE(r.ok) << r.message;
  cm::forwardKinematics(m, d, r.q);
  cm::updateFramePlacements(m, d);
  const auto& s = robot.contacts[1];
  const cm::SE3& X = d.X_world_frame[static_cast<std::size_t>(s.frame_id)];
  std::vector<Eigen::Vector2d> pts;
  for (const auto& v : s.vertices) pts.push_back(X.act(v).head<2>());
  const Eigen::Vector3d com = cm::centerOfMass(m, d, r.q);
  EXPECT_TRUE(inside_hull(pts, com.head<2>(), 0.005)) << com.transpose();
}
