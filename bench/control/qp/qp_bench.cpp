// Solver on the three problem families, cold and warm, with IPOPT on the same problems in the
// same binary (ratios side by side). Run:
//   build/bin/qp_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// Counters: iters = mean working-set changes per solve; for IPOPT, the largest relative
// difference of objective and x against Solver over the sequence (checked once at setup).
// At the end, a table of IPOPT's CPU-time median over each of Solver's (ratios measured in this
// one process, so they hold on a loaded machine too).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/control/qp/problems.hpp"
#include "control/qp/condensed_factor.hpp"
#include "control/qp/solver.hpp"
#ifdef CORNICHE_HAVE_IPOPT
#include "control/qp/reference/ipopt_reference.hpp"
#endif

namespace corniche::qp::bench {
namespace {

constexpr int kCycles = 40;

const Sequence& family(const std::string& name) {
  static std::map<std::string, Sequence> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Sequence s;
  if (name == "lipm16")
    s = lipm_walking(kCycles);
  else if (name == "wholebody60")
    s = whole_body(36, 8, kCycles);
  else if (name == "wholebody100")
    s = whole_body(40, 20, kCycles);
  else if (name == "preview240")
    s = multi_contact_preview(2, kCycles);
  else
    s = multi_contact_preview(4, kCycles);
  return cache.emplace(name, std::move(s)).first->second;
}

// cold: working set reset and everything re-factorised on every solve
void BM_Cold(benchmark::State& state, const std::string& name) {
  const Sequence& seq = family(name);
  Solver solver(seq.problems[0].dimensions());
  solver.settings().warm_start = false;
  size_t i = 0;
  long iters = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    const Result r = solver.solve(seq.problems[i], UpdateAll);
    iters += r.iterations;
    failures += r.status != Status::Optimal;
    ++solves;
    i = (i + 1) % seq.problems.size();
  }
  state.counters["iters"] = double(iters) / double(solves);
  state.counters["failures"] = double(failures);
}

// How H evolves in a warm sequence: as the family says (constant for LIPM and preview), the
// same H but flagged UpdateHessian (a caller that always flags it), or a new H every cycle
// (scaled by 1 + 1e-3 sin t: the preview window's schedule shifted).
enum class HessianMode { AsFamily, SameButFlagged, New };

// warm: consecutive cycles from the previous working set
void BM_Warm(benchmark::State& state, const std::string& name, HessianMode mode) {
  const Sequence& base = family(name);
  Sequence seq = base;
  unsigned changed = base.changed;
  if (mode != HessianMode::AsFamily) changed |= UpdateHessian;
  if (mode == HessianMode::New)
    for (size_t t = 0; t < seq.problems.size(); ++t)
      seq.problems[t].H *= 1.0 + 1e-3 * std::sin(double(t));
  Solver solver(seq.problems[0].dimensions());
  solver.solve(seq.problems.back(), UpdateAll);
  size_t i = 0;
  long iters = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    const Result r = solver.solve(seq.problems[i], i == 0 ? unsigned(UpdateAll) : changed);
    iters += r.iterations;
    failures += r.status != Status::Optimal;
    ++solves;
    i = (i + 1) % seq.problems.size();
  }
  state.counters["iters"] = double(iters) / double(solves);
  state.counters["failures"] = double(failures);
}

// warm with a new H every cycle, as BM_Warm/New, but through the structure: the factor of
// H = ΨᵀWΨ + R comes from the Riccati recursion (CondensedFactor, timed) and the solve is
// solve_factored. Checked once against the dense solve of the same sequence (x_rel_diff).
void BM_WarmRiccati(benchmark::State& state, const std::string& name) {
  const Sequence& base = family(name);
  Sequence seq = base;
  for (size_t t = 0; t < seq.problems.size(); ++t)
    seq.problems[t].H *= 1.0 + 1e-3 * std::sin(double(t));
  const int K = static_cast<int>(base.mpc_A.size());
  const int nx = static_cast<int>(base.mpc_A[0].rows()),
            nu = static_cast<int>(base.mpc_B[0].cols());
  CondensedFactor cf(K, nx, nu);
  cf.A = base.mpc_A;
  cf.B = base.mpc_B;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(K * nu, K * nu);
  auto load = [&](size_t t) {  // the new H of cycle t: W and R scaled as H is
    const double scale = 1.0 + 1e-3 * std::sin(double(t));
    for (int k = 0; k < K; ++k) {
      cf.W[k] = scale * base.mpc_W[k];
      cf.R[k] = scale * base.mpc_R[k];
    }
  };
  double x_diff = 0.0;
  {
    Solver dense(seq.problems[0].dimensions()), structured(seq.problems[0].dimensions());
    for (size_t t = 0; t < seq.problems.size(); ++t) {
      load(t);
      cf.compute(F);
      dense.solve(seq.problems[t]);
      structured.solve_factored(seq.problems[t], F, Triangle::Upper);
      x_diff = std::max(x_diff, (structured.x() - dense.x()).lpNorm<Eigen::Infinity>() /
                                    std::max(1.0, dense.x().lpNorm<Eigen::Infinity>()));
    }
  }
  Solver solver(seq.problems[0].dimensions());
  load(seq.problems.size() - 1);
  cf.compute(F);
  solver.solve_factored(seq.problems.back(), F, Triangle::Upper);
  size_t i = 0;
  long iters = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    state.PauseTiming();
    load(i);
    state.ResumeTiming();
    failures += cf.compute(F) >= 0;
    const Result r = solver.solve_factored(
        seq.problems[i], F, Triangle::Upper,
        i == 0 ? unsigned(UpdateAll) : unsigned(UpdateHessian | UpdateVectors));
    iters += r.iterations;
    failures += r.status != Status::Optimal;
    ++solves;
    i = (i + 1) % seq.problems.size();
  }
  state.counters["iters"] = double(iters) / double(solves);
  state.counters["failures"] = double(failures);
  state.counters["x_rel_diff"] = x_diff;
}

#ifdef CORNICHE_HAVE_IPOPT
void BM_Ipopt(benchmark::State& state, const std::string& name) {
  const Sequence& seq = family(name);
  reference::IpoptQp ipopt(1e-10);
  // agreement with Solver over the whole sequence, checked once outside the timing
  double obj_diff = 0.0, x_diff = 0.0;
  Solver solver(seq.problems[0].dimensions());
  for (const Problem& p : seq.problems) {
    solver.solve(p);
    const reference::IpoptResult r = ipopt.solve(p);
    obj_diff = std::max(obj_diff, std::abs(r.objective - objective(p, solver.x())) /
                                      std::max(1.0, std::abs(r.objective)));
    x_diff = std::max(x_diff, (r.x - solver.x()).lpNorm<Eigen::Infinity>() /
                                  std::max(1.0, r.x.lpNorm<Eigen::Infinity>()));
  }
  size_t i = 0;
  long iters = 0, solves = 0, failures = 0;
  for (auto _ : state) {
    const reference::IpoptResult r = ipopt.solve(seq.problems[i]);
    iters += r.iterations;
    failures += !r.optimal;
    ++solves;
    i = (i + 1) % seq.problems.size();
  }
  state.counters["iters"] = double(iters) / double(solves);
  state.counters["failures"] = double(failures);
  state.counters["obj_rel_diff"] = obj_diff;
  state.counters["x_rel_diff"] = x_diff;
}
#endif

// The console output, plus the ratio table once every benchmark ran. Times are CPU-time
// medians (the aggregate "median" with repetitions, else the single run), in ms.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter() : ConsoleReporter(OO_None) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (r.error_occurred || !(median || single)) continue;
      const std::string name = r.run_name.function_name;
      ms_[name] = r.GetAdjustedCPUTime();
      const auto it = r.counters.find("obj_rel_diff");
      if (it != r.counters.end()) obj_diff_[name] = it->second.value;
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    std::FILE* out = stdout;
    bool header = false;
    for (const char* family :
         {"lipm16", "wholebody60", "wholebody100", "preview240", "preview480"}) {
      const std::string f = family;
      const auto ipopt = ms_.find(f + "/ipopt");
      if (ipopt == ms_.end()) continue;
      if (!header) {
        std::fprintf(out,
                     "\nIPOPT / Solver, CPU-time medians of this process (ms; ratio in "
                     "parentheses):\n%-13s %9s %18s %18s %18s %18s %12s\n",
                     "family", "ipopt", "cold", "warm", "warm_new_H", "new_H_riccati",
                     "obj_rel_diff");
        header = true;
      }
      std::fprintf(out, "%-13s %9.3f", family, ipopt->second);
      for (const char* mode : {"corniche_cold", "corniche_warm", "corniche_warm_new_H",
                               "corniche_warm_new_H_riccati"}) {
        const auto it = ms_.find(f + "/" + mode);
        if (it == ms_.end())
          std::fprintf(out, " %18s", "-");
        else
          std::fprintf(out, " %8.4f (%6.0fx)", it->second, ipopt->second / it->second);
      }
      const auto d = obj_diff_.find(f + "/ipopt");
      std::fprintf(out, " %12.1e\n", d == obj_diff_.end() ? 0.0 : d->second);
    }
    std::fflush(out);
  }

 private:
  std::map<std::string, double> ms_, obj_diff_;
};

void register_all() {
  for (const char* name : {"lipm16", "wholebody60", "wholebody100", "preview240", "preview480"}) {
    const std::string n = name;
    benchmark::RegisterBenchmark((n + "/corniche_cold").c_str(), BM_Cold, n)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark((n + "/corniche_warm").c_str(), BM_Warm, n, HessianMode::AsFamily)
        ->Unit(benchmark::kMillisecond);
    if (family(n).changed != UpdateAll) {
      benchmark::RegisterBenchmark((n + "/corniche_warm_same_H_flagged").c_str(), BM_Warm, n,
                                   HessianMode::SameButFlagged)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark((n + "/corniche_warm_new_H").c_str(), BM_Warm, n,
                                   HessianMode::New)
          ->Unit(benchmark::kMillisecond);
    }
    if (!family(n).mpc_A.empty())
      benchmark::RegisterBenchmark((n + "/corniche_warm_new_H_riccati").c_str(), BM_WarmRiccati, n)
          ->Unit(benchmark::kMillisecond);
#ifdef CORNICHE_HAVE_IPOPT
    benchmark::RegisterBenchmark((n + "/ipopt").c_str(), BM_Ipopt, n)
        ->Unit(benchmark::kMillisecond);
#endif
  }
}

}  // namespace
}  // namespace corniche::qp::bench

int main(int argc, char** argv) {
  corniche::qp::bench::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  corniche::qp::bench::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
