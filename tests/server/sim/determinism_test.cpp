// Two runs of the same scene with the same commands are bit-identical, and reset() replays
// the first run exactly.
#include <gtest/gtest.h>

#include <cstring>

#include "sim_fixture.hpp"

namespace corniche::sim {
namespace {

// A run with changing PD targets (a knee bend) and a box dropped near the feet.
std::vector<double> run(World& w) {
  std::vector<double> trace;
  const int nj = w.robot().model.nj;
  const int knee = w.robot().model.jointId("l_knee");
  Eigen::VectorXd q_ref = w.initial_q().tail(nj), v_ref = Eigen::VectorXd::Zero(nj);
  for (int k = 0; k < 1500; ++k) {
    q_ref[knee] = w.initial_q()[7 + knee] + 0.1 * std::sin(0.005 * k);
    w.set_position_targets(q_ref, v_ref);
    w.step();
    for (int i = 0; i < w.q().size(); ++i) trace.push_back(w.q()[i]);
    for (int i = 0; i < w.v().size(); ++i) trace.push_back(w.v()[i]);
    for (const auto& c : w.contacts())
      for (int i = 0; i < 6; ++i) trace.push_back(c.wrench[i]);
    for (const auto& o : w.objects())
      for (int i = 0; i < 3; ++i) trace.push_back(o.pose.translation()[i]);
  }
  return trace;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SimDeterminism, SameSceneSameCommandsSameBits) {
  const scene::Scene s = testing::scene_from(R"(
terrain:
  - {type: plane, name: floor, friction: 0.8}
objects:
  - {name: box, size: [0.2, 0.2, 0.2], mass: 2, position: [0.45, 0.3, 0.4], rpy: [0.3, 0.2, 0.1]}
)");
  World a(testing::mistral(), s);
  World b(testing::mistral(), s);
  const auto ta = run(a);
  const auto tb = run(b);
  EXPECT_TRUE(bit_identical(ta, tb));
  a.reset();
  EXPECT_EQ(a.steps(), 0);
  EXPECT_TRUE(bit_identical(run(a), ta));
}

}  // namespace
}  // namespace corniche::sim
