// The joint-space inertia matrix built by the composite-rigid-body algorithm and its LTL
// factor against Bullet's own articulated-body algorithm (calcAccelerationDeltasMultiDof, an
// independent method: it never forms M): M^-1 b agrees for random b at random configurations,
// M times Bullet's response gives b back, and a contact row's response agrees on both robots.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "server/sim/bullet_robot.hpp"
#include "server/sim/joint_space_inertia.hpp"
#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

// Bullet's M^-1 b by its articulated-body algorithm at the multibody's configuration.
struct BulletResponse {
  btAlignedObjectArray<btScalar> r;
  btAlignedObjectArray<btVector3> v;
  btAlignedObjectArray<btMatrix3x3> m;
  void prepare(btMultiBody& mb) {
    mb.clearForcesAndTorques();
    mb.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1e-3, r, v, m, false, false, false);
  }
  Eigen::VectorXd operator()(const btMultiBody& mb, const Eigen::VectorXd& b) {
    Eigen::VectorXd x(b.size());
    mb.calcAccelerationDeltasMultiDof(b.data(), x.data(), r, v);
    return x;
  }
};

void check_robot(const model::Model& m, int trials) {
  ShapeStore shapes;
  BulletRobot robot(m, shapes, {});
  btMultiBody& mb = robot.multibody();
  const int n = mb.getNumDofs() + 6;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  JointSpaceInertia H(true);
  BulletResponse aba;
  for (int t = 0; t < trials; ++t) {
    robot.set_state(testing::random_q(m, rng), Eigen::VectorXd::Zero(m.nv));
    aba.prepare(mb);
    ASSERT_TRUE(H.factorize(mb));
    ASSERT_EQ(H.size(), n);
    const auto& M = H.mass_matrix();
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    for (int k = 0; k < 4; ++k) {
      Eigen::VectorXd b(n);
      for (int i = 0; i < n; ++i) b[i] = g(rng);
      const Eigen::VectorXd ref = aba(mb, b);
      Eigen::VectorXd x(n);
      H.solve(b.data(), x.data());
      EXPECT_LT((x - ref).norm(), 1e-11 * ref.norm()) << "trial " << t;
      // M itself, checked on Bullet's response alone (no factor involved)
      EXPECT_LT((M * ref - b).norm(), 1e-11 * b.norm()) << "trial " << t;
      // in place
      H.solve(b.data(), b.data());
      EXPECT_EQ((b - x).cwiseAbs().maxCoeff(), 0.0);
    }
    // a contact row on a distal link (sparse right-hand side: only its chain)
    const int link = mb.getNumLinks() - 1;
    Eigen::VectorXd jac(n);
    btAlignedObjectArray<btScalar> sr;
    btAlignedObjectArray<btVector3> sv;
    btAlignedObjectArray<btMatrix3x3> sm;
    const btVector3 p = mb.getLink(link).m_cachedWorldTransform.getOrigin() + btVector3(0.01, 0, 0);
    mb.fillContactJacobianMultiDof(link, p, btVector3(0.2, -0.3, 0.9).normalized(), jac.data(), sr,
                                   sv, sm);
    const Eigen::VectorXd ref = aba(mb, jac);
    Eigen::VectorXd x(n);
    H.solve(jac.data(), x.data());
    EXPECT_LT((x - ref).norm(), 1e-11 * ref.norm());
    // a link's six-direction Jacobian against Bullet's, and its six responses in one pass
    for (int l : {link, link / 2, 0, -1}) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J(6, n), R(6, n);
      const btVector3 o = l < 0 ? mb.getBasePos() + btVector3(0.1, -0.2, 0.05)
                                : mb.getLink(l).m_cachedWorldTransform.getOrigin();
      H.link_jacobian(mb, l, o, J.data());
      R = J;
      H.solve_columns(R.data(), 6);
      for (int k = 0; k < 6; ++k) {
        btVector3 e(0, 0, 0);
        e[k % 3] = 1.0;
        const btVector3 zero(0, 0, 0);
        Eigen::VectorXd ref_j(n);
        mb.fillConstraintJacobianMultiDof(l, o, k < 3 ? zero : e, k < 3 ? e : zero, ref_j.data(),
                                          sr, sv, sm);
        EXPECT_LT((J.row(k).transpose() - ref_j).cwiseAbs().maxCoeff(), 1e-12)
            << "link " << l << " row " << k;
        const Eigen::VectorXd ref_r = aba(mb, ref_j);
        EXPECT_LT((R.row(k).transpose() - ref_r).norm(), 1e-11 * ref_r.norm())
            << "link " << l << " row " << k;
      }
    }
  }
}

TEST(SimJointSpaceInertia, MatchesBulletsArticulatedBodyResponseOnMistral) {
  check_robot(testing::mistral().model, 10);
}

TEST(SimJointSpaceInertia, MatchesBulletsArticulatedBodyResponseOnJvrc1) {
  const std::string dir = CORNICHE_SHARED_DIR "/robots/jvrc1";
  if (!std::filesystem::exists(dir + "/urdf/jvrc1.urdf"))
    GTEST_SKIP() << "JVRC-1 not found in " << dir;
  const model::RobotDescription r =
      model::loadRobotDescription(testing::source("tests/control/model/data/jvrc1.yaml"));
  check_robot(r.model, 5);
}

}  // namespace
}  // namespace corniche::sim
