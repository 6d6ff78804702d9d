// corniche-qp [--json] FILE.qps...: solves each QPS file and prints one line per file.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "control/qp/qps.hpp"
#include "control/qp/solver.hpp"

namespace {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else
      o += c;
  }
  return o + "\"";
}

void usage(std::FILE* to) {
  std::fputs(
      "usage: corniche-qp [--json] FILE.qps...\n"
      "Solves each free-MPS QPS file (ROWS, COLUMNS, RHS, RANGES, BOUNDS, QUADOBJ) with\n"
      "Corniche's dense active-set QP solver and prints one line per file; with --json, one\n"
      "JSON object per line: {\"file\", \"status\", \"objective\", \"iterations\", \"solve_ms\"}.\n"
      "Exit status: 0 if every file was solved to optimality, 1 otherwise, 2 on usage errors.\n",
      to);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace corniche::qp;
  bool json = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0)
      json = true;
    else if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (argv[i][0] == '-' && argv[i][1] != '\0') {
      std::fprintf(stderr, "corniche-qp: unknown option '%s'\n", argv[i]);
      usage(stderr);
      return 2;
    } else
      files.emplace_back(argv[i]);
  }
  if (files.empty()) {
    usage(stderr);
    return 2;
  }
  int failures = 0;
  for (const std::string& file : files) {
    QpsModel model;
    try {
      model = read_qps(file);
    } catch (const QpsError& e) {
      ++failures;
      if (json)
        std::printf(
            "{\"file\":%s,\"status\":\"invalid_input\",\"objective\":null,"
            "\"iterations\":0,\"solve_ms\":0,\"message\":%s}\n",
            json_string(file).c_str(), json_string(e.what()).c_str());
      else
        std::printf("%s: read error: %s\n", file.c_str(), e.what());
      std::fflush(stdout);
      continue;
    }
    const Dimensions d = model.problem.dimensions();
    Solver solver(d);
    const Result r = solver.solve(model.problem);
    const double obj = r.objective + model.objective_constant;
    if (r.status != Status::Optimal) ++failures;
    if (json) {
      std::printf(
          "{\"file\":%s,\"status\":\"%s\",\"objective\":%.17g,\"iterations\":%d,"
          "\"solve_ms\":%.6f,\"n\":%d,\"n_eq\":%d,\"n_ineq\":%d,\"message\":%s}\n",
          json_string(file).c_str(), to_string(r.status), obj, r.iterations, r.solve_ms, d.n,
          d.n_eq, d.n_ineq, json_string(r.message).c_str());
    } else {
      std::printf("%s: %s  objective %.12g  iterations %d  %.3f ms  (n %d, eq %d, ineq %d)%s%s\n",
                  file.c_str(), to_string(r.status), obj, r.iterations, r.solve_ms, d.n, d.n_eq,
                  d.n_ineq, r.status == Status::Optimal ? "" : "  ",
                  r.status == Status::Optimal ? "" : r.message);
    }
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}
