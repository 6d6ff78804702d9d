// Reading and writing QPs in the free-MPS QPS format (Maros–Meszaros: ROWS, COLUMNS, RHS,
// RANGES, BOUNDS, QUADOBJ). Setup-time code: errors are exceptions naming file and line.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "control/qp/solver.hpp"

namespace corniche::qp {

/// A QP read from a QPS file: the problem, its constant term and the names of rows/columns.
struct QpsModel {
  std::string name;                    ///< NAME record (may be empty)
  Problem problem{Dimensions{}};       ///< ½xᵀHx + gᵀx with equalities, ranges, bounds
  double objective_constant = 0.0;     ///< minus the RHS entry of the objective row
  std::vector<std::string> columns;    ///< (n) variable names
  std::vector<std::string> eq_rows;    ///< (n_eq) names of the equality rows
  std::vector<std::string> ineq_rows;  ///< (n_ineq) names of the inequality rows (L, G, ranged)
};

/// Error in a QPS file; what() reads "FILE:LINE: reason".
class QpsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads a free-MPS QPS file. Throws QpsError naming the file and line on malformed input.
QpsModel read_qps(const std::string& path);

/// Parses QPS text; `source` is the name used in error messages.
QpsModel parse_qps(const std::string& text, const std::string& source);

/// Writes `model` as free-MPS QPS text (full precision, round-trips through parse_qps).
std::string format_qps(const QpsModel& model);

/// Writes `model` to `path`. Throws QpsError if the file cannot be written.
void write_qps(const std::string& path, const QpsModel& model);

}  // namespace corniche::qp
