// A fixed workload for instruction counts (valgrind --tool=callgrind), which, unlike timings,
// do not depend on the load of the machine: every problem of a family solved `repeats` times,
// cold (working set reset, H factorised) or warm (consecutive cycles), as qp_bench does.
//   valgrind --tool=callgrind --toggle-collect='corniche::qp::Solver::solve_impl*'
//            build/bin/qp_profile wholebody100 cold 5
// Prints the number of solves and the mean working-set changes, so Ir / solves is comparable.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/control/qp/problems.hpp"
#include "control/qp/solver.hpp"

using namespace corniche::qp;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr,
                 "usage: qp_profile lipm16|wholebody60|wholebody100|preview240|"
                 "preview480 cold|warm REPEATS\n");
    return 2;
  }
  const std::string name = argv[1], mode = argv[2];
  const int repeats = std::atoi(argv[3]);
  constexpr int kCycles = 40;
  bench::Sequence s;
  if (name == "lipm16")
    s = bench::lipm_walking(kCycles);
  else if (name == "wholebody60")
    s = bench::whole_body(36, 8, kCycles);
  else if (name == "wholebody100")
    s = bench::whole_body(40, 20, kCycles);
  else if (name == "preview240")
    s = bench::multi_contact_preview(2, kCycles);
  else if (name == "preview480")
    s = bench::multi_contact_preview(4, kCycles);
  else {
    std::fprintf(stderr, "unknown family %s\n", name.c_str());
    return 2;
  }
  const bool cold = mode == "cold";
  Solver solver(s.problems[0].dimensions());
  solver.settings().warm_start = !cold;
  if (!cold) solver.solve(s.problems.back(), UpdateAll);
  long solves = 0, iterations = 0, failures = 0;
  for (int k = 0; k < repeats; ++k)
    for (size_t t = 0; t < s.problems.size(); ++t) {
      const unsigned changed = cold || t == 0 ? unsigned(UpdateAll) : s.changed;
      const Result r = solver.solve(s.problems[t], changed);
      ++solves;
      iterations += r.iterations;
      failures += r.status != Status::Optimal;
    }
  std::printf("%s %s: %ld solves, %.2f iterations per solve, %ld failures\n", name.c_str(),
              mode.c_str(), solves, double(iterations) / double(solves), failures);
  return failures == 0 ? 0 : 1;
}
