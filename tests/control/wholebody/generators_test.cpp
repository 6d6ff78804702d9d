#include "control/wholebody/generators.hpp"

#include <gtest/gtest.h>

#include <random>

namespace cw = corniche::wholebody;

namespace {

Eigen::Matrix2Xd sole() {
  Eigen::Matrix2Xd v(2, 4);
  v << 0.12, -0.08, -0.08, 0.12,  //
      0.05, 0.05, -0.05, -0.05;
  return v;
}

}  // namespace

// Any non-negative combination of generators is a wrench inside the friction pyramid with its
// CoP in the sole polygon (checked by the independent cone test).
TEST(Generators, NonNegativeCombinationsStayInWrenchCone) {
  const Eigen::Matrix2Xd v = sole();
  Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, cw::kConeEdges * 4);
  cw::contact_generators(v, 0.7, W);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd lambda(W.cols());
    for (int i = 0; i < lambda.size(); ++i)
      lambda(i) = u(rng) * (trial % 3 == 0 ? (i % 5 == 0) : 1);
    if (lambda.sum() == 0.0) lambda(0) = 1.0;
    const Eigen::Matrix<double, 6, 1> w = W * lambda;
    EXPECT_TRUE(cw::wrench_in_contact_cone(w, v, 0.7)) << w.transpose();
  }
}

// Pure normal force at the polygon centre: fz = weight, no moment; and an outside CoP fails.
TEST(Generators, ConeTestRejectsCopOutsideAndSliding) {
  const Eigen::Matrix2Xd v = sole();
  Eigen::Matrix<double, 6, 1> w;
  w << 0, 0, 100, 0, 0, 0;
  EXPECT_TRUE(cw::wrench_in_contact_cone(w, v, 0.5));
  w << 0, 0, 100, 0, -100 * 0.2, 0;  // CoP x = 0.2 > 0.12
  EXPECT_FALSE(cw::wrench_in_contact_cone(w, v, 0.5));
  w << 60, 0, 100, 0, 0, 0;  // |f_t| = 60 > 0.5 * 100
  EXPECT_FALSE(cw::wrench_in_contact_cone(w, v, 0.5));
  w << 0, 0, -1, 0, 0, 0;  // pulling
  EXPECT_FALSE(cw::wrench_in_contact_cone(w, v, 0.5));
}

// Edges have unit length and make the angle atan(μ/√2·√2)=atan(μ) with the normal... inside it.
TEST(Generators, EdgesAreUnitAndInsideTheCone) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> W(6, cw::kConeEdges);
  cw::point_contact_generators(0.8, W);
  for (int j = 0; j < cw::kConeEdges; ++j) {
    EXPECT_NEAR(W.col(j).head<3>().norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::hypot(W(0, j), W(1, j)) / W(2, j), 0.8, 1e-12);  // on the circular cone
    EXPECT_TRUE(W.col(j).tail<3>().isZero());
  }
}
