// URDF loading: fixed-joint merging, mimic handling, mesh resolution and the error cases.
#include "control/model/urdf.hpp"

#include <fstream>

#include "control/model/crba.hpp"
#include "control/model/kinematics.hpp"
#include "tests/control/model/robots.hpp"

namespace corniche::model::test {
namespace {

namespace fs = std::filesystem;

// Writes a URDF into a temporary file and returns its path.
std::string writeUrdf(const std::string& name, const std::string& body) {
  const fs::path dir = fs::temp_directory_path() / "corniche_model_urdf_test";
  fs::create_directories(dir);
  const fs::path p = dir / (name + ".urdf");
  std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n"
                   << body << "\n</robot>\n";
  return p.string();
}

std::string link(const std::string& name, double mass = 1.0, const std::string& extra = "") {
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"0 0 -0.1\"/><mass value=\"" +
         std::to_string(mass) +
         "\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
         "</inertial>" +
         extra + "</link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 -0.2\"/><axis xyz=\"0 1 0\"/>"
         "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>" +
         extra + "</joint>";
}

void expectError(const std::string& path, const std::string& fragment) {
  try {
    loadUrdf(path);
    FAIL() << "expected an error containing '" << fragment << "'";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Urdf, FixedJointsAreMergedWithExactInertia) {
  // A massless root on a fixed joint above a 2 kg link, then a 1 kg link on a fixed joint:
  // one body of 3 kg whose CoM and inertia are the exact combination.
  const std::string p =
      writeUrdf("merge", "<link name=\"root\"/>" + link("a", 2.0) + link("b", 1.0) +
                             link("c", 0.5) + joint("j0", "fixed", "root", "a") +
                             joint("j1", "fixed", "a", "b") + joint("j2", "revolute", "b", "c"));
  const Model m = loadUrdf(p);
  ASSERT_EQ(m.nj, 1);
  EXPECT_EQ(m.bodies.size(), 2u);
  EXPECT_NEAR(m.bodies[0].inertia.m, 3.0, 1e-12);
  // a's CoM at z = -0.2 - 0.1, b's at -0.4 - 0.1 (root frame): (2 * -0.3 + 1 * -0.5) / 3.
  EXPECT_NEAR(m.bodies[0].inertia.com().z(), (2 * -0.3 + 1 * -0.5) / 3.0, 1e-12);
  const double Ixx = 0.01 + 0.01 + 2 * std::pow(-0.3 - m.bodies[0].inertia.com().z(), 2) +
                     1 * std::pow(-0.5 - m.bodies[0].inertia.com().z(), 2);
  EXPECT_NEAR(m.bodies[0].inertia.inertiaAboutCom()(0, 0), Ixx, 1e-12);
  // Merged links remain frames, placed in the body.
  ASSERT_GE(m.frameId("b"), 0);
  EXPECT_EQ(m.frames[m.frameId("b")].type, Frame::Type::Link);
  EXPECT_NEAR(m.frames[m.frameId("b")].X_body_frame.p.z(), -0.4, 1e-12);
  EXPECT_NEAR(m.bodies[1].X_parent_joint.p.z(), -0.6, 1e-12);
}

TEST(Urdf, MimicJointsAreLockedWithAWarning) {
  const std::string p = writeUrdf(
      "mimic", link("base", 5.0) + link("a") + link("b") + joint("j1", "revolute", "base", "a") +
                   joint("j2", "revolute", "a", "b",
                         "<mimic joint=\"j1\" multiplier=\"2\" offset=\"0.3\"/>"));
  const Model m = loadUrdf(p);
  EXPECT_EQ(m.nj, 1);
  ASSERT_EQ(m.locked_joints.size(), 1u);
  EXPECT_EQ(m.locked_joints[0], "j2");
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find("mimic"), std::string::npos);
  // Locked at its offset: frame b is rotated by 0.3 about y in body a.
  const SE3& X = m.frames[m.frameId("b")].X_body_frame;
  EXPECT_NEAR(std::atan2(X.R(0, 2), X.R(0, 0)), 0.3, 1e-12);
}

TEST(Urdf, ErrorsNameTheProblem) {
  expectError(writeUrdf("massless_root",
                        "<link name=\"r\"/><link name=\"a\"/>" + joint("j", "fixed", "r", "a")),
              "no mass");
  expectError(writeUrdf("massless_leaf",
                        link("r", 2.0) + "<link name=\"a\"/>" + joint("j", "revolute", "r", "a")),
              "joint 'j' moves no mass");
  expectError(
      writeUrdf("negative", link("r", 2.0) + link("a", -1.0) + joint("j", "revolute", "r", "a")),
      "negative mass");
  // urdfdom itself rejects "nan" in an origin; our own check covers what it lets through.
  EXPECT_THROW(
      loadUrdf(writeUrdf("nan", link("r", 2.0) + link("a") +
                                    "<joint name=\"j\" type=\"revolute\"><parent link=\"r\"/>"
                                    "<child link=\"a\"/><origin xyz=\"nan 0 0\"/><axis xyz=\"0 1 "
                                    "0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
                                    "velocity=\"1\"/></joint>")),
      ModelError);
  expectError(
      writeUrdf("triangle", link("r", 2.0) +
                                "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" "
                                "iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
                                "</link>" +
                                joint("j", "revolute", "r", "a")),
      "triangle");
  expectError(writeUrdf("mesh", link("r", 2.0,
                                     "<visual><geometry><mesh filename=\"package://"
                                     "nowhere/m.dae\"/></geometry></visual>")),
              "package://nowhere/m.dae");
  expectError(writeUrdf("syntax", "<link name=\"r\">"), "urdfdom could not parse");
  UrdfOptions bad;
  bad.effort_limits["nope"] = 3.0;
  EXPECT_THROW(loadUrdf(writeUrdf("override", link("r", 2.0)), bad), ModelError);
}

TEST(Urdf, UnknownReferencesAreErrors) {
  expectError(writeUrdf("mimic_unknown",
                        link("base", 5.0) + link("a") +
                            joint("j1", "revolute", "base", "a",
                                  "<mimic joint=\"ghost\" multiplier=\"1\" offset=\"0\"/>")),
              "mimics unknown joint 'ghost'");
  const std::string p =
      writeUrdf("frames", link("base", 5.0) + link("a") + joint("j1", "revolute", "base", "a"));
  UrdfOptions o;
  o.extra_frames.push_back({"tool", "nowhere", SE3::Identity()});
  EXPECT_THROW(loadUrdf(p, o), ModelError);
  o.extra_frames = {{"a", "base", SE3::Identity()}};  // clashes with a link name
  EXPECT_THROW(loadUrdf(p, o), ModelError);
  o.extra_frames = {
      {"tool", "a", SE3::fromXyzRpy(Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d::Zero())},
      {"tip", "tool", SE3::fromXyzRpy(Eigen::Vector3d(0, 0, -0.1), Eigen::Vector3d::Zero())}};
  const Model m = loadUrdf(p, o);
  const Frame& tip = m.frames[m.frameId("tip")];
  EXPECT_EQ(tip.type, Frame::Type::Extra);
  EXPECT_EQ(tip.body, 1);
  EXPECT_NEAR(tip.X_body_frame.p.z(), -0.2, 1e-12);
  UrdfOptions lock;
  lock.locked_joints["j1"] = 0.2;
  const Model locked = loadUrdf(p, lock);
  EXPECT_EQ(locked.nj, 0);
  EXPECT_NEAR(locked.total_mass, 6.0, 1e-12);
}

TEST(Urdf, PrismaticAndContinuousJoints) {
  const std::string p = writeUrdf("kinds", link("r", 3.0) + link("a") + link("b") +
                                               joint("slide", "prismatic", "r", "a") +
                                               joint("spin", "continuous", "a", "b"));
  const Model m = loadUrdf(p);
  ASSERT_EQ(m.nj, 2);
  EXPECT_EQ(m.bodies[1].joint_type, JointType::Prismatic);
  EXPECT_EQ(m.bodies[2].joint_type, JointType::Continuous);
  EXPECT_TRUE(std::isinf(m.q_upper(1)));
  Data d(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  q(7) = 0.25;
  forwardKinematics(m, d, q);
  EXPECT_NEAR(d.X_world_body[1].p.y(), 0.25, 1e-12);  // slides along its y axis
}

TEST(Urdf, JvrcLoadsWithMergedSensorsAndResolvedMeshes) {
  if (!jvrcPresent()) GTEST_SKIP() << "JVRC-1 not found under " CORNICHE_SHARED_DIR;
  // No package_dirs given: package://jvrc_description is found from the URDF's ancestors.
  const Model m = loadUrdf(std::string(CORNICHE_SHARED_DIR) + "/robots/jvrc1/urdf/jvrc1.urdf");
  EXPECT_EQ(m.nj, 34);  // 44 revolute - 10 mimic fingers
  EXPECT_EQ(m.nv, 40);
  EXPECT_NEAR(m.total_mass, 62.4, 1e-9);
  EXPECT_EQ(m.locked_joints.size(), 10u);
  EXPECT_EQ(m.bodies[0].name, "base_link");
  EXPECT_NEAR(m.bodies[0].inertia.m, 10.0, 1e-12);  // PELVIS_S merged into the massless root
  EXPECT_GE(m.frameId("rfsensor"), 0);
  int meshes = 0;
  for (const auto& b : m.bodies)
    for (const auto& g : b.collisions) {
      ASSERT_EQ(g.type, Geometry::Type::Mesh);
      EXPECT_TRUE(fs::exists(g.mesh_path)) << g.mesh_path;
      ++meshes;
    }
  EXPECT_EQ(meshes, 35);
}

}  // namespace
}  // namespace corniche::model::test
