// Tests of control/qp/qps: the hand-written files and their known optima, every section's
// semantics, errors naming the line, and read → write → read round trips.
#include "control/qp/qps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "control/qp/solver.hpp"
#include "tests/control/qp/random_qp.hpp"

namespace corniche::qp {
namespace {

const std::string kData = CORNICHE_SOURCE_DIR "/tests/control/qp/data/";

struct KnownFile {
  const char* file;
  double objective;       // including the objective constant
  std::vector<double> x;  // the optimum, from the analysis in the file's header comment
};

TEST(Qps, HandWrittenFilesReachTheirKnownOptima) {
  const KnownFile files[] = {
      {"qptest.qps", 4.371875, {0.7625, 0.475}},
      {"hs21.qps", -99.96, {2.0, 0.0}},
      {"ranged_simplex.qps", 11.0 / 48.0, {7.0 / 12.0, 1.0 / 12.0, 1.0 / 3.0}},
      {"lp_vertex.qps", -5.0, {3.0, 1.0}},
      {"box_coupled.qps", -16.0, {1.0, 2.0, -1.0}},
  };
  for (const KnownFile& f : files) {
    const QpsModel m = read_qps(kData + f.file);
    Solver s(m.problem.dimensions());
    const Result r = s.solve(m.problem);
    ASSERT_EQ(r.status, Status::Optimal) << f.file << ": " << r.message;
    EXPECT_NEAR(r.objective + m.objective_constant, f.objective, 1e-9) << f.file;
    ASSERT_EQ(s.x().size(), static_cast<Eigen::Index>(f.x.size())) << f.file;
    for (size_t i = 0; i < f.x.size(); ++i) EXPECT_NEAR(s.x()[i], f.x[i], 1e-9) << f.file;
    const KktResiduals k = kkt_residuals(m.problem, s.x(), s.y_eq(), s.y_ineq(), s.y_bounds());
    EXPECT_LE(k.max(), 1e-9) << f.file;
  }
}

TEST(Qps, SectionsMeanWhatTheStandardSays) {
  const std::string text =
      "NAME T\n"
      "ROWS\n N cost\n N free\n E e1\n L l1\n G g1\n E re\n E rn\n L rl\n"
      "COLUMNS\n"
      " a cost 1 e1 1\n a l1 2 g1 3\n a free 9\n"
      " b re 1 rn 1\n b rl 1\n"
      "RHS\n rhs cost 2.5 e1 4\n rhs l1 5 g1 6\n re 1 rn 1\n rl 3\n"
      "RANGES\n rng re 2 rn -2\n rl 1\n"
      "BOUNDS\n UP bnd a -1\n LO bnd b -2\n UP bnd b 1e30\n"
      "QUADOBJ\n a a 2\n b a 0.5\n b b 3\n"
      "ENDATA\n";
  const QpsModel m = parse_qps(text, "t.qps");
  const Problem& p = m.problem;
  EXPECT_EQ(m.name, "T");
  ASSERT_EQ(p.dimensions().n, 2);
  ASSERT_EQ(p.dimensions().n_eq, 1);    // e1 (re and rn are ranged: inequalities)
  ASSERT_EQ(p.dimensions().n_ineq, 5);  // l1 g1 re rn rl; the free row is dropped
  EXPECT_EQ(m.objective_constant, -2.5);
  EXPECT_EQ(p.g[0], 1.0);
  EXPECT_EQ(p.H(0, 0), 2.0);
  EXPECT_EQ(p.H(1, 0), 0.5);
  EXPECT_EQ(p.H(0, 1), 0.5);
  EXPECT_EQ(p.H(1, 1), 3.0);
  EXPECT_EQ(p.b_eq[0], 4.0);
  EXPECT_EQ(p.A_eq(0, 0), 1.0);
  EXPECT_EQ(p.u[0], 5.0);
  EXPECT_TRUE(std::isinf(p.l[0]));  // L
  EXPECT_EQ(p.l[1], 6.0);
  EXPECT_TRUE(std::isinf(p.u[1]));  // G
  EXPECT_EQ(p.l[2], 1.0);
  EXPECT_EQ(p.u[2], 3.0);  // E, R > 0: [rhs, rhs + R]
  EXPECT_EQ(p.l[3], -1.0);
  EXPECT_EQ(p.u[3], 1.0);  // E, R < 0: [rhs - |R|, rhs]
  EXPECT_EQ(p.l[4], 2.0);
  EXPECT_EQ(p.u[4], 3.0);                           // L, ranged: [rhs - |R|, rhs]
  EXPECT_TRUE(std::isinf(p.lb[0]) && p.lb[0] < 0);  // UP < 0 with default lower bound
  EXPECT_EQ(p.ub[0], -1.0);
  EXPECT_EQ(p.lb[1], -2.0);
  EXPECT_TRUE(std::isinf(p.ub[1]));
}

void expect_error_on_line(const std::string& text, int line, const std::string& what) {
  try {
    parse_qps(text, "bad.qps");
    ADD_FAILURE() << "no error for: " << what;
  } catch (const QpsError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("bad.qps:" + std::to_string(line) + ":", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(Qps, MalformedFilesNameTheLine) {
  const std::string head = "NAME X\nROWS\n N obj\n L c\nCOLUMNS\n";
  expect_error_on_line(head + " x c abc\n", 6, "not a number");
  expect_error_on_line(head + " x nowhere 1\n", 6, "unknown row 'nowhere'");
  expect_error_on_line(head + " x c 1 c\n", 6, "COLUMNS line");
  expect_error_on_line("NAME X\nROWS\n Q obj\n", 3, "unknown row type");
  expect_error_on_line(head + " x c 1\nBOUNDS\n XX b x 1\n", 8, "unknown bound type");
  expect_error_on_line(head + " x c 1\nBOUNDS\n UP b y 1\n", 8, "unknown column 'y'");
  expect_error_on_line(head + " x c 1\nQUADOBJ\n x x\n", 8, "QUADOBJ line");
  expect_error_on_line(head + " x c 1\nFOO\n", 7, "unknown section");
  expect_error_on_line("NAME X\nROWS\n L c\nCOLUMNS\n x c 1\nENDATA\n", 0, "no objective");
  EXPECT_THROW(read_qps(kData + "does-not-exist.qps"), QpsError);
}

void expect_same_problem(const Problem& a, const Problem& b) {
  ASSERT_EQ(a.dimensions().n, b.dimensions().n);
  ASSERT_EQ(a.dimensions().n_eq, b.dimensions().n_eq);
  ASSERT_EQ(a.dimensions().n_ineq, b.dimensions().n_ineq);
  // the lower triangle of H is what the format stores
  EXPECT_EQ(Eigen::MatrixXd(a.H.triangularView<Eigen::Lower>()),
            Eigen::MatrixXd(b.H.triangularView<Eigen::Lower>()));
  EXPECT_EQ(a.g, b.g);
  EXPECT_EQ(a.A_eq, b.A_eq);
  EXPECT_EQ(a.b_eq, b.b_eq);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.lb, b.lb);
  EXPECT_EQ(a.ub, b.ub);
  for (Eigen::Index i = 0; i < a.l.size(); ++i) {
    EXPECT_EQ(a.l[i], b.l[i]) << i;
    // u of a ranged row is written as l + (u - l): equal to rounding
    if (a.u[i] != b.u[i]) {
      EXPECT_NEAR(a.u[i], b.u[i], 1e-14 * (1 + std::abs(a.u[i]))) << i;
    }
  }
}

TEST(Qps, RoundTripOfTheDataFiles) {
  for (const char* f :
       {"qptest.qps", "hs21.qps", "ranged_simplex.qps", "lp_vertex.qps", "box_coupled.qps"}) {
    const QpsModel a = read_qps(kData + f);
    const QpsModel b = parse_qps(format_qps(a), "written");
    expect_same_problem(a.problem, b.problem);
    EXPECT_EQ(a.objective_constant, b.objective_constant) << f;
    EXPECT_EQ(a.columns, b.columns) << f;
    EXPECT_EQ(a.ineq_rows, b.ineq_rows) << f;
  }
}

TEST(Qps, RoundTripOfRandomProblemsThroughAFile) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 5; ++trial) {
    QpsModel a;
    const testing::KnownQp k = testing::random_known_qp({12, 3, 10}, 10, 0.4, rng);
    a.problem = k.problem;
    a.problem.H = a.problem.H.triangularView<Eigen::Lower>();
    a.problem.H = a.problem.H.selfadjointView<Eigen::Lower>();
    a.objective_constant = 1.25;
    a.problem.l[0] = -INFINITY;
    a.problem.u[0] = INFINITY;                   // a free row must survive too
    a.problem.lb[1] = a.problem.ub[1] = k.x[1];  // fixed where the optimum is: still feasible
    const std::string path = ::testing::TempDir() + "/corniche_qp_roundtrip.qps";
    write_qps(path, a);
    const QpsModel b = read_qps(path);
    std::remove(path.c_str());
    expect_same_problem(a.problem, b.problem);
    EXPECT_EQ(b.objective_constant, 1.25);
    Solver s1(a.problem.dimensions()), s2(b.problem.dimensions());
    ASSERT_EQ(s1.solve(a.problem).status, Status::Optimal);
    ASSERT_EQ(s2.solve(b.problem).status, Status::Optimal);
    EXPECT_LT((s1.x() - s2.x()).lpNorm<Eigen::Infinity>(), 1e-12);
  }
}

}  // namespace
}  // namespace corniche::qp
