// The same simulation on JVRC-1 from ../shared/robots/jvrc1: COLLADA meshes with their node
// transforms and unit scale, a standing robot carrying its weight, and the dynamics check.
// Skipped with a message when the shared folder is absent.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "control/model/configuration.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"
#include "server/sim/bullet_robot.hpp"
#include "server/sim/shapes.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

const std::string kUrdf = CORNICHE_SHARED_DIR "/robots/jvrc1/urdf/jvrc1.urdf";
const std::string kYaml = testing::source("tests/control/model/data/jvrc1.yaml");

#define SKIP_WITHOUT_JVRC()            \
  if (!std::filesystem::exists(kUrdf)) \
  GTEST_SKIP() << "JVRC-1 not found at " << kUrdf << " (../shared absent)"

const model::RobotDescription& jvrc() {
  static const model::RobotDescription r = model::loadRobotDescription(kYaml);
  return r;
}

TEST(SimJvrc, MeshHullIsTheMeshsConvexSet) {
  SKIP_WITHOUT_JVRC();
  // the hull's support in any direction is the mesh's own farthest vertex (a sampled hull
  // loses vertices: the foot's flat sole came out with one of its eight corners)
  ShapeStore shapes;
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const char* name : {"L_ANKLE_P_S", "R_KNEE_S", "WAIST_R_S"}) {
    const std::string path =
        CORNICHE_SHARED_DIR "/robots/jvrc1/meshes/" + std::string(name) + ".dae";
    if (!std::filesystem::exists(path)) continue;
    const auto* hull =
        static_cast<const btConvexHullShape*>(shapes.mesh_hull(path, Eigen::Vector3d::Ones()));
    const std::vector<btVector3>& verts = shapes.mesh_vertices(path);
    for (int k = 0; k < 200; ++k) {
      const btVector3 d = btVector3(g(rng), g(rng), g(rng)).normalized();
      btScalar mesh = -1e9;
      for (const btVector3& v : verts) mesh = std::max(mesh, v.dot(d));
      // 0.1 mm: btConvexHullComputer rebuilds its vertices from an integer grid (seen 50 um);
      // the sampled hull was off by 3-5 mm at the sole
      EXPECT_NEAR(hull->localGetSupportingVertexWithoutMargin(d).dot(d), mesh, 1e-4) << name;
    }
  }
}

TEST(SimJvrc, MeshesSitOnTheirLinks) {
  SKIP_WITHOUT_JVRC();
  // Each link's mesh, read with its node transforms and unit scale, encloses the body's
  // centre of mass (the URDF's inertials are independent data): a dropped node transform
  // (e.g. the knee mesh's -0.357 m offset) or a wrong unit would move the mesh off it.
  const model::Model& m = jvrc().model;
  int checked = 0;
  for (const model::Body& b : m.bodies) {
    if (b.inertia.m <= 0.0 || b.collisions.empty()) continue;
    Eigen::AlignedBox3d box;
    for (const model::Geometry& g : b.collisions) {
      ASSERT_EQ(g.type, model::Geometry::Type::Mesh);
      for (const btVector3& v : load_mesh_vertices(g.mesh_path)) {
        const Eigen::Vector3d p(v.x() * g.scale.x(), v.y() * g.scale.y(), v.z() * g.scale.z());
        box.extend(Eigen::Vector3d(g.X_body_geometry.R * p + g.X_body_geometry.p));
      }
    }
    const double slack = 0.02;
    const Eigen::AlignedBox3d grown(box.min().array() - slack, box.max().array() + slack);
    EXPECT_TRUE(grown.contains(b.inertia.com()))
        << b.name << " com " << b.inertia.com().transpose() << " mesh box " << box.min().transpose()
        << " / " << box.max().transpose();
    // no mesh of a humanoid link is larger than a metre (a unit error would make it so)
    EXPECT_LT(box.sizes().maxCoeff(), 1.0) << b.name;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(SimJvrc, StandsAndCarriesItsWeight) {
  SKIP_WITHOUT_JVRC();
  const model::RobotDescription& r = jvrc();
  World w(r, testing::flat_floor());
  const Eigen::VectorXd q0 = w.initial_q();
  // static feed-forward from the model (see standing_test.cpp)
  const model::Model& m = r.model;
  model::Data data(m);
  const Eigen::VectorXd g = model::generalizedGravity(m, data, q0);
  model::computeJointJacobians(m, data, q0);
  Eigen::MatrixXd Jc(12, m.nv);
  model::Matrix6Xd J(6, m.nv);
  model::frameJacobian(m, data, r.endEffectorFrame("left_foot"), model::ReferenceFrame::Local, J);
  Jc.topRows(6) = J;
  model::frameJacobian(m, data, r.endEffectorFrame("right_foot"), model::ReferenceFrame::Local, J);
  Jc.bottomRows(6) = J;
  const Eigen::MatrixXd A = Jc.leftCols(6).transpose();
  const Eigen::VectorXd F = A.transpose() * (A * A.transpose()).ldlt().solve(g.head(6));
  w.set_feedforward(g.tail(m.nj) - Jc.rightCols(m.nj).transpose() * F);
  // mc_rtc's half-sitting does not put the soles exactly flat (foot pitch 0.01 rad), so
  // the feet land on an edge and rock a little before settling: bounds are looser than
  // Mistral's. The weight is carried on average.
  double fz = 0.0;
  for (int k = 0; k < 2000; ++k) {
    w.step();
    if (k >= 1500)
      for (const SurfaceContact& c : w.contacts()) fz += c.wrench[2] / 500.0;
  }
  EXPECT_LT((w.q().head<2>() - q0.head<2>()).norm(), 0.03);
  EXPECT_NEAR(w.q()[2], q0[2], 0.01);
  EXPECT_NEAR(fz, w.robot_mass() * 9.81, 0.01 * w.robot_mass() * 9.81);
}

TEST(SimJvrc, BulletAgreesWithModelForwardDynamics) {
  SKIP_WITHOUT_JVRC();
  model::DescriptionOptions opts;
  opts.apply_rotor_inertia = false;
  const model::RobotDescription r = model::loadRobotDescription(kYaml, opts);
  const model::Model& m = r.model;
  for (const model::Body& b : m.bodies)
    if (b.inertia.m <= 0.0)
      GTEST_SKIP() << "body " << b.name << " is massless; Bullet needs mass > 0 everywhere";
  ShapeStore shapes;
  BulletRobot robot(m, shapes, {});
  model::Data data(m);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  btMultiBody& mb = robot.multibody();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = model::randomConfiguration(m, rng);
    Eigen::VectorXd v(m.nv), tau = Eigen::VectorXd::Zero(m.nv);
    for (int i = 0; i < m.nv; ++i) v[i] = n(rng);
    for (int j = 0; j < m.nj; ++j) tau[6 + j] = 5.0 * n(rng);
    const Eigen::VectorXd a = model::aba(m, data, q, v, tau);
    robot.set_state(q, v);
    mb.clearForcesAndTorques();
    mb.addBaseForce(to_bt(Eigen::Vector3d(mb.getBaseMass() * m.gravity)));
    for (int k = 0; k < mb.getNumLinks(); ++k)
      mb.addLinkForce(k, to_bt(Eigen::Vector3d(mb.getLinkMass(k) * m.gravity)));
    for (int j = 0; j < m.nj; ++j) mb.addJointTorque(j, tau[6 + j]);
    Eigen::VectorXd qd0(m.nj);
    for (int j = 0; j < m.nj; ++j) qd0[j] = mb.getJointVel(j);
    btAlignedObjectArray<btScalar> rs;
    btAlignedObjectArray<btVector3> vs;
    btAlignedObjectArray<btMatrix3x3> ms;
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1e-3, rs, vs, ms, false, false, false);
    double err = 0.0;
    for (int j = 0; j < m.nj; ++j)
      err = std::max(err, std::abs((mb.getJointVel(j) - qd0[j]) / 1e-3 - a[6 + j]));
    EXPECT_LT(err, 1e-6 * (1.0 + a.cwiseAbs().maxCoeff())) << trial;
  }
}

}  // namespace
}  // namespace corniche::sim
