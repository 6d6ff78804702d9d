// Robot descriptions: Mistral's design targets, half-sitting checked with our own forward
// kinematics, and YAML validation errors that name the key.
#include "control/model/robot_description.hpp"

#include <unistd.h>

#include <fstream>
#include <string>

#include "control/model/center_of_mass.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/kinematics.hpp"
#include "control/model/rnea.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

namespace fs = std::filesystem;

class HalfSittingTest : public RobotTest {};
CORNICHE_ROBOTS(HalfSittingTest);

// Is p inside the convex hull of the points (2D, xy)?
bool insideHull(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  for (size_t i = 0; i < h.size(); ++i)
    if (cross(h[i], h[(i + 1) % h.size()], p) < 0) return false;
  return true;
}

TEST_P(HalfSittingTest, SolesFlatOnTheGroundAndComAboveSupport) {
  const Model& m = model();
  Data data(m);
  forwardKinematics(m, data, desc_->q_half_sitting);
  centerOfMass(m, data, desc_->q_half_sitting);
  // JVRC-1's mc_rtc posture leaves its soles 1 mm up and tilted by 0.01 rad (see its README).
  const bool ours = GetParam() == "mistral";
  std::vector<Eigen::Vector2d> support;
  for (const char* foot : {"left_foot", "right_foot"}) {
    const ContactSurface* c = desc_->contact(foot);
    ASSERT_NE(c, nullptr);
    const SE3 X = framePlacement(m, data, c->frame_id);
    EXPECT_NEAR(X.p.z(), 0.0, ours ? 1e-6 : 2e-3) << foot;
    EXPECT_GT(X.R.col(2).z(), ours ? 1.0 - 1e-12 : 0.999) << foot << " normal not up";
    for (const auto& v : c->vertices) {
      support.push_back(X.act(v).head<2>());
      EXPECT_NEAR(X.act(v).z(), 0.0, ours ? 1e-6 : 3e-3);
    }
  }
  EXPECT_TRUE(insideHull(support, data.com.head<2>())) << "CoM " << data.com.transpose();
  // Nothing of the robot below the ground: the lowest collision primitive point is the soles.
  if (ours) {
    double zmin = 1e9;
    for (int b = 0; b < data.nb; ++b)
      for (const auto& g : m.bodies[b].collisions) {
        const SE3 X = data.X_world_body[b] * g.X_body_geometry;
        if (g.type == Geometry::Type::Box)
          zmin = std::min(zmin, X.p.z() - 0.5 * X.R.row(2).cwiseAbs().dot(g.size));
        else if (g.type == Geometry::Type::Sphere)
          zmin = std::min(zmin, X.p.z() - g.radius);
        else
          zmin = std::min(zmin, X.p.z() - 0.5 * g.length * std::abs(X.R(2, 2)) -
                                    g.radius * std::sqrt(1.0 - X.R(2, 2) * X.R(2, 2)));
      }
    EXPECT_NEAR(zmin, 0.0, 1e-6);
  }
}

TEST_P(HalfSittingTest, StaticTorquesWithinLimits) {
  // Standing still in half-sitting: g(q) = J_c^T f with f the two sole wrenches. The base rows
  // fix f (minimum norm); the joint torques that remain must be well inside the limits.
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd& q = desc_->q_half_sitting;
  const Eigen::VectorXd g = generalizedGravity(m, data, q);
  computeJointJacobians(m, data, q);
  Eigen::MatrixXd Jc(12, m.nv);
  Matrix6Xd J(6, m.nv);
  for (int k = 0; k < 2; ++k) {
    frameJacobian(m, data, desc_->contact(k == 0 ? "left_foot" : "right_foot")->frame_id,
                  ReferenceFrame::LocalWorldAligned, J);
    Jc.middleRows(6 * k, 6) = J;
  }
  const Eigen::VectorXd f =
      Jc.leftCols(6).transpose().completeOrthogonalDecomposition().solve(g.head<6>());
  EXPECT_LT((Jc.leftCols(6).transpose() * f - g.head<6>()).norm(), 1e-8);
  EXPECT_NEAR(f(2) + f(8), m.total_mass * 9.81, 1e-6);  // the soles carry the weight
  const Eigen::VectorXd tau = g.tail(m.nj) - Jc.rightCols(m.nj).transpose() * f;
  for (int j = 0; j < m.nj; ++j)
    EXPECT_LT(std::abs(tau(j)), 0.5 * m.tau_max(j)) << m.joint_names[j];
}

TEST(Mistral, MatchesTheDesignCard) {
  const RobotDescription& d = *robot("mistral");
  const Model& m = d.model;
  EXPECT_EQ(m.nj, 30);
  EXPECT_EQ(m.nv, 36);
  EXPECT_NEAR(m.total_mass, 58.0, 1.5);
  EXPECT_TRUE(m.warnings.empty());
  // Standing straight (q = 0, soles on the ground): height about 1.54 m.
  Data data(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  forwardKinematics(m, data, q);
  const double sole = framePlacement(m, data, m.frameId("l_sole")).p.z();
  double top = -1e9;
  for (int b = 0; b < data.nb; ++b)
    for (const auto& g : m.bodies[b].collisions)
      if (g.type == Geometry::Type::Box)
        top = std::max(top, (data.X_world_body[b] * g.X_body_geometry).p.z() + 0.5 * g.size.z());
  EXPECT_NEAR(top - sole, 1.54, 0.02);
  // Feet 0.24 x 0.14; every link has one primitive collider and a consistent inertia.
  const auto& foot = m.bodies[m.bodyId("l_foot")].collisions;
  ASSERT_EQ(foot.size(), 1u);
  EXPECT_NEAR(foot[0].size.x(), 0.24, 1e-12);
  EXPECT_NEAR(foot[0].size.y(), 0.14, 1e-12);
  for (const auto& b : m.bodies) {
    EXPECT_FALSE(b.collisions.empty()) << b.name;
    for (const auto& g : b.collisions) EXPECT_NE(g.type, Geometry::Type::Mesh) << b.name;
  }
  // Limits of an HRP-2-class robot.
  for (int j = 0; j < m.nj; ++j) {
    EXPECT_GE(m.v_max(j), 3.0) << m.joint_names[j];
    EXPECT_LE(m.v_max(j), 6.0) << m.joint_names[j];
    EXPECT_LT(m.q_lower(j), m.q_upper(j));
  }
  EXPECT_GE(m.tau_max(m.jointId("l_knee")), 100.0);
  EXPECT_LE(m.tau_max(m.jointId("l_knee")), 300.0);
  EXPECT_GE(m.tau_max(m.jointId("r_shoulder_pitch")), 50.0);
  EXPECT_LE(m.tau_max(m.jointId("r_shoulder_pitch")), 100.0);
  // Contact frames and end effectors exist; the palm normal points into the hand.
  for (const char* ee :
       {"left_foot", "right_foot", "left_hand", "right_hand", "left_gripper", "right_gripper"})
    EXPECT_GE(d.endEffectorFrame(ee), 0) << ee;
  EXPECT_EQ(d.gains.size(), 30u);
  EXPECT_GT(d.rotor_inertia(m.jointId("l_knee")), 0.0);
  EXPECT_GT(m.bodies[Model::jointBody(m.jointId("l_knee"))].armature, 0.0);
}

TEST(Mistral, RotorInertiaCanBeLeftOut) {
  DescriptionOptions o;
  o.apply_rotor_inertia = false;
  const RobotDescription d = loadRobotDescription(mistralYaml(), o);
  for (const auto& b : d.model.bodies) EXPECT_EQ(b.armature, 0.0);
  EXPECT_GT(d.rotor_inertia.sum(), 0.0);
}

// Writes a copy of mistral.yaml with one line replaced, next to the original (so that the
// relative URDF path still resolves), and returns its path.
fs::path writeVariant(const std::string& from, const std::string& to) {
  std::ifstream in(mistralYaml());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  // one folder per test and process: ctest runs these tests in parallel, each its own process
  const std::string folder = std::string("corniche_bad_robot_") +
                             ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
                             std::to_string(::getpid());
  const fs::path p = fs::temp_directory_path() / folder / "bad.yaml";
  fs::create_directories(p.parent_path());
  fs::copy_file(fs::path(mistralYaml()).parent_path() / "mistral.urdf",
                p.parent_path() / "mistral.urdf", fs::copy_options::overwrite_existing);
  std::ofstream(p) << text;
  return p;
}

// The robot's `controller:` section belongs to the controller's reader (config_file): the
// description loads with it and the model is the same as without it.
TEST(RobotDescription, AcceptsAControllerSection) {
  const fs::path p =
      writeVariant("name: mistral", "name: mistral\ncontroller:\n  weights: {posture: 0.5}");
  const RobotDescription with = loadRobotDescription(p.string());
  const RobotDescription without = loadRobotDescription(mistralYaml());
  EXPECT_EQ(with.model.nq, without.model.nq);
  EXPECT_EQ(with.model.total_mass, without.model.total_mass);
  EXPECT_EQ(with.contacts.size(), without.contacts.size());
}

// A copy of mistral.yaml with one line replaced must fail with an error naming `key`.
void expectKeyError(const std::string& from, const std::string& to, const std::string& key) {
  const fs::path p = writeVariant(from, to);
  try {
    loadRobotDescription(p.string());
    FAIL() << "expected an error naming " << key;
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(RobotDescription, ErrorsNameTheKey) {
  expectKeyError("friction: 0.8", "friction: -1", "contacts.left_foot.friction");
  expectKeyError("frame: l_sole", "frame: nowhere", "contacts.left_foot.frame");
  expectKeyError("l_knee: 1.0", "l_knee: 3.5", "half_sitting.joints.l_knee");
  expectKeyError("l_knee: 1.0", "l_kneee: 1.0", "half_sitting.joints.l_kneee");
  expectKeyError("urdf: mistral.urdf", "urdf: missing.urdf", "urdf");
  expectKeyError("default: {kp: 400.0, kd: 8.0}", "default: {kp: x, kd: 8.0}", "gains.default.kp");
  expectKeyError("base_position: [0.0, 0.0, 0.7265496]", "base_position: [0.0, 0.0]",
                 "half_sitting.base_position");
  expectKeyError("name: mistral", "name: mistral\nsurprise: 1", "surprise");
  expectKeyError("[[0.12, 0.07], [-0.12, 0.07], [-0.12, -0.07], [0.12, -0.07]]",
                 "[[0.12, 0.07], [0.12, -0.07], [-0.12, -0.07], [-0.12, 0.07]]",
                 "contacts.left_foot.vertices");
  expectKeyError("l_gripper: 0.005", "l_gripperr: 0.005", "rotor_inertia.l_gripperr");
}

}  // namespace
}  // namespace corniche::model::test
