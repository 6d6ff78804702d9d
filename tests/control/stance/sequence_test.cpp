// Classification of transitions, timings chained by eq. (17), CoP half-planes of eq. (11).
#include <gtest/gtest.h>

#include "control/stance/sequence.hpp"
#include "tests/control/preview/scenarios.hpp"

namespace corniche::stance {
namespace {

using preview::testing::foot;

TEST(Contact, CopRowsAcceptInsideAndRejectOutside) {
  const std::vector<Eigen::Vector2d> poly = preview::testing::rectangle(0.1, 0.05);
  EXPECT_EQ(check_polygon(poly), "");
  const std::vector<CopRow> rows = cop_rows(poly);
  const double fz = 100.0;
  auto inside = [&](double px, double py) {
    // CoP (px, py) ⇔ l̃x = py fz, l̃y = −px fz
    const Eigen::Vector3d w(py * fz, -px * fz, fz);
    for (const CopRow& r : rows)
      if (r.coeffs.dot(w) < -1e-12) return false;
    return true;
  };
  EXPECT_TRUE(inside(0, 0));
  EXPECT_TRUE(inside(0.099, 0.049));
  EXPECT_FALSE(inside(0.101, 0));
  EXPECT_FALSE(inside(0, -0.051));
  std::vector<Eigen::Vector2d> cw(poly.rbegin(), poly.rend());
  EXPECT_NE(check_polygon(cw), "");
}

TEST(Sequence, WalkAlternatesReleaseAndMakeWithEquation17Timings) {
  const StanceSequence seq = build_sequence(preview::testing::walking_stances(3), {});
  ASSERT_EQ(seq.transitions.size(), 6u);
  const TimingParameters p;
  for (std::size_t i = 0; i < seq.transitions.size(); ++i) {
    const Transition& t = seq.transitions[i];
    EXPECT_EQ(t.kind, TransitionKind::Move);
    EXPECT_EQ(t.move, i % 2 == 0 ? MoveKind::Release : MoveKind::Make);
    const double v0 = t.move == MoveKind::Make ? p.v0_length : p.v0_distance;
    EXPECT_NEAR(t.end - t.start, transition_duration(p, t.start, t.distance, v0), 1e-12);
    EXPECT_NEAR(seq.times[i + 1], t.end, 1e-12);
    if (t.move == MoveKind::Make) {
      ASSERT_TRUE(t.swing.has_value());
      EXPECT_NEAR(t.distance, t.swing->length(), 1e-9);  // l is the swing path length
      const Contact& target = seq.stances[i + 1].contacts[t.moving_contact];
      EXPECT_LT((t.swing->position(t.end) - target.position()).norm(), 1e-12);
    } else {
      EXPECT_NEAR(t.distance, (seq.stances[i + 1].com - seq.stances[i].com).norm(), 1e-12);
    }
  }
  EXPECT_EQ(seq.active_stance(seq.times[2] + 1e-6), 2);
}

TEST(Sequence, SameContactsAreASupportTransitionTimedByCoMDistance) {
  std::vector<Stance> st(2);
  for (auto& s : st) {
    s.contacts = {foot("left_foot", 0, 0.1), foot("right_foot", 0, -0.1)};
    s.com_given = true;
  }
  st[0].com = {0, 0, 0.8};
  st[1].com = {0.05, 0.02, 0.75};
  const StanceSequence seq = build_sequence(st, {});
  ASSERT_EQ(seq.transitions.size(), 1u);
  EXPECT_EQ(seq.transitions[0].kind, TransitionKind::Support);
  const double d = (st[1].com - st[0].com).norm();
  EXPECT_NEAR(seq.transitions[0].distance, d, 1e-12);
  EXPECT_NEAR(seq.times[1], std::max(0.3, d / 0.75), 1e-12);
}

TEST(Sequence, TwoContactChangesAtOnceAreRejected) {
  std::vector<Stance> st(2);
  st[0].contacts = {foot("left_foot", 0, 0.1), foot("right_foot", 0, -0.1)};
  st[1].contacts = {foot("left_foot", 0.3, 0.1), foot("right_foot", 0.3, -0.1)};
  EXPECT_THROW(build_sequence(st, {}), SequenceError);
}

TEST(Sequence, GivenDurationOverridesTheHeuristic) {
  std::vector<Stance> st = preview::testing::walking_stances(1);
  st[1].duration = 1.234;
  const StanceSequence seq = build_sequence(st, {});
  EXPECT_NEAR(seq.times[1] - seq.times[0], 1.234, 1e-12);
}

}  // namespace
}  // namespace corniche::stance
