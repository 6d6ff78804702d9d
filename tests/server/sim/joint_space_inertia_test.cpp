// The joint-space inertia matrix built by the composite-rigid-body algorithm and its LTL
// factor against Bullet's own articulated-body algorithm (calcAccelerationDeltasMultiDof, an
// independent method: it never forms M): M^-1 b agrees for random b at random configurations,
// M times Bullet's response gives b back, and a contact row's response agrees on both robots.
#include <gtest/gtest.h>

#include <algorithm>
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

// The split solve on root paths (what the link-space contact iterations use): for two links'
// six-direction Jacobians J_a, J_b, Z = L^-T J^T computed on each link's root path gives
// J_a M^-1 J_b^T = Z_a^T Z_b summed over the paths' common prefix, and L^-1 of Z_a (scattered)
// gives M^-1 J_a^T, both against Bullet's articulated-body responses.
void check_chains(const model::Model& m, int trials) {
  ShapeStore shapes;
  BulletRobot robot(m, shapes, {});
  btMultiBody& mb = robot.multibody();
  const int n = mb.getNumDofs() + 6;
  std::mt19937 rng(5);
  JointSpaceInertia H;
  BulletResponse aba;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int last = mb.getNumLinks() - 1;
  const std::vector<int> links = {-1, 0, last / 3, last / 2, last};
  for (int t = 0; t < trials; ++t) {
    robot.set_state(testing::random_q(m, rng), Eigen::VectorXd::Zero(m.nv));
    aba.prepare(mb);
    ASSERT_TRUE(H.factorize(mb));
    std::vector<Rows> J(links.size()), R(links.size()), Z(links.size());
    std::vector<std::vector<int>> path(links.size());
    for (std::size_t a = 0; a < links.size(); ++a) {
      const int l = links[a];
      const btVector3 o =
          l < 0 ? mb.getBasePos() : mb.getLink(l).m_cachedWorldTransform.getOrigin();
      J[a].resize(6, n);
      H.link_jacobian(mb, l, o, J[a].data());
      R[a].resize(6, n);
      for (int k = 0; k < 6; ++k) R[a].row(k) = aba(mb, J[a].row(k).transpose()).transpose();
      H.chain(l, path[a]);
      // a path starts at the root and each dof's parent is the one before it
      ASSERT_GE(path[a].size(), 6u);
      for (int k = 0; k < 6; ++k) EXPECT_EQ(path[a][static_cast<std::size_t>(k)], k);
      const int ps = static_cast<int>(path[a].size());
      for (int q = 0; q < n; ++q) {
        const bool on = std::find(path[a].begin(), path[a].end(), q) != path[a].end();
        if (!on) {
          EXPECT_EQ(J[a].col(q).cwiseAbs().maxCoeff(), 0.0) << "link " << l << " dof " << q;
        }
      }
      Z[a].resize(ps, 6);
      for (int r = 0; r < ps; ++r)
        Z[a].row(r) = J[a].col(path[a][static_cast<std::size_t>(r)]).transpose();
      H.chain_half_solve(path[a].data(), ps, Z[a].data(), 6);
      // L^-1 of the scattered Z is M^-1 J^T
      for (int k = 0; k < 6; ++k) {
        Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
        for (int r = 0; r < ps; ++r) x[path[a][static_cast<std::size_t>(r)]] = Z[a](r, k);
        H.forward_solve(x.data());
        EXPECT_LT((x - R[a].row(k).transpose()).norm(), 1e-11 * x.norm()) << "link " << l;
      }
    }
    for (std::size_t a = 0; a < links.size(); ++a)
      for (std::size_t b = 0; b < links.size(); ++b) {
        std::size_t common = 0;
        while (common < std::min(path[a].size(), path[b].size()) &&
               path[a][common] == path[b][common])
          ++common;
        const int c = static_cast<int>(common);
        const Eigen::Matrix<double, 6, 6> G = Z[a].topRows(c).transpose() * Z[b].topRows(c);
        const Eigen::Matrix<double, 6, 6> ref = J[a] * R[b].transpose();
        EXPECT_LT((G - ref).cwiseAbs().maxCoeff(), 1e-11 * ref.cwiseAbs().maxCoeff())
            << "links " << links[a] << ", " << links[b];
      }
  }
}

TEST(SimJointSpaceInertia, ChainSolvesMatchBulletsResponsesOnMistral) {
  check_chains(testing::mistral().model, 5);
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
