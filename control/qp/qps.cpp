// Free-MPS QPS reader and writer (the format of the Maros–Meszaros convex QP test set).
//
// Objective ½xᵀQx + cᵀx + c0: c from the COLUMNS entries of the first N row, c0 = -(its RHS),
// Q from QUADOBJ (lower triangle, each off-diagonal once) or QMATRIX (both triangles).
// Rows: E → equality (unless ranged), L/G/ranged → two-sided inequality; other N rows are free
// and dropped. Default bounds 0 ≤ x < ∞; |values| ≥ 1e30 mean infinity.
#include "control/qp/qps.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>

namespace corniche::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMpsInfinity = 1e30;

struct RawRow {
  std::string name;
  char type = 'N';  // N, E, L, G
  double rhs = 0.0;
  double range = 0.0;
  bool has_range = false;
};

struct Entry {
  int row, col;
  double value;
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : in_(text), source_(source) {}

  QpsModel parse() {
    std::string line;
    std::string section;
    while (std::getline(in_, line)) {
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty() || line[0] == '*') continue;
      split(line);
      if (tokens_.empty()) continue;
      if (line[0] != ' ' && line[0] != '\t') {  // a section header starts in column 1
        section = tokens_[0];
        if (section == "NAME") {
          name_ = tokens_.size() > 1 ? tokens_[1] : "";
        } else if (section == "ENDATA") {
          ended_ = true;
          break;
        } else if (section == "OBJSENSE") {
          if (tokens_.size() > 1) objsense(tokens_[1]);
        } else if (section != "ROWS" && section != "COLUMNS" && section != "RHS" &&
                   section != "RANGES" && section != "BOUNDS" && section != "QUADOBJ" &&
                   section != "QMATRIX" && section != "QSECTION") {
          fail("unknown section '" + section + "'");
        }
        continue;
      }
      if (section == "ROWS")
        rows_line();
      else if (section == "COLUMNS")
        columns_line();
      else if (section == "RHS")
        rhs_line();
      else if (section == "RANGES")
        ranges_line();
      else if (section == "BOUNDS")
        bounds_line();
      else if (section == "QUADOBJ" || section == "QSECTION")
        quad_line(false);
      else if (section == "QMATRIX")
        quad_line(true);
      else if (section == "OBJSENSE")
        objsense(tokens_[0]);
      else
        fail("data line outside any section");
    }
    if (objective_row_ < 0) fail_at(0, "no objective (N) row in ROWS");
    if (maximise_) fail_at(0, "OBJSENSE MAX is not supported (negate the objective)");
    return build();
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { fail_at(line_no_, why); }
  [[noreturn]] void fail_at(int line, const std::string& why) const {
    throw QpsError(source_ + ":" + std::to_string(line) + ": " + why);
  }

  void split(const std::string& line) {
    tokens_.clear();
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      size_t j = i;
      while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
      if (j > i) tokens_.push_back(line.substr(i, j - i));
      i = j;
    }
  }

  double number(const std::string& t) const {
    double v = 0.0;
    const char* end = t.data() + t.size();
    const auto [ptr, ec] = std::from_chars(t.data(), end, v);
    if (ec != std::errc() || ptr != end) {
      // from_chars rejects "inf"/"+1e30" forms some writers use: fall back to strtod
      char* stop = nullptr;
      v = std::strtod(t.c_str(), &stop);
      if (stop == t.c_str() || *stop != '\0') fail("'" + t + "' is not a number");
    }
    if (std::isnan(v)) fail("'" + t + "' is NaN");
    if (v >= kMpsInfinity) return kInf;
    if (v <= -kMpsInfinity) return -kInf;
    return v;
  }

  void objsense(const std::string& s) {
    if (s == "MAX" || s == "MAXIMIZE")
      maximise_ = true;
    else if (s != "MIN" && s != "MINIMIZE")
      fail("unknown OBJSENSE '" + s + "'");
  }

  int row_index(const std::string& name) const {
    const auto it = row_of_.find(name);
    if (it == row_of_.end()) fail("unknown row '" + name + "'");
    return it->second;
  }
  int col_index(const std::string& name) const {
    const auto it = col_of_.find(name);
    if (it == col_of_.end()) fail("unknown column '" + name + "'");
    return it->second;
  }

  void rows_line() {
    if (tokens_.size() != 2) fail("a ROWS line is 'TYPE NAME'");
    const std::string& t = tokens_[0];
    if (t.size() != 1 || std::string("NELG").find(t[0]) == std::string::npos)
      fail("unknown row type '" + t + "' (expected N, E, L or G)");
    if (row_of_.count(tokens_[1])) fail("duplicate row '" + tokens_[1] + "'");
    row_of_[tokens_[1]] = static_cast<int>(rows_.size());
    if (t[0] == 'N' && objective_row_ < 0) objective_row_ = static_cast<int>(rows_.size());
    rows_.push_back(RawRow{tokens_[1], t[0]});
  }

  void columns_line() {
    if (tokens_.size() >= 3 && tokens_[1] == "'MARKER'") return;  // integer markers: ignored
    if (tokens_.size() != 3 && tokens_.size() != 5)
      fail("a COLUMNS line is 'COLUMN ROW VALUE [ROW VALUE]'");
    auto it = col_of_.find(tokens_[0]);
    int col;
    if (it == col_of_.end()) {
      col = static_cast<int>(columns_.size());
      col_of_[tokens_[0]] = col;
      columns_.push_back(tokens_[0]);
    } else {
      col = it->second;
    }
    for (size_t k = 1; k + 1 < tokens_.size(); k += 2) {
      const int row = row_index(tokens_[k]);
      const double v = number(tokens_[k + 1]);
      if (std::isinf(v)) fail("infinite coefficient");
      entries_.push_back({row, col, v});
    }
  }

  // RHS and RANGES: optional set name, then one or two (row, value) pairs.
  template <class F>
  void pairs(const char* what, F&& apply) {
    const size_t first = tokens_.size() % 2 == 1 ? 1 : 0;
    if (tokens_.size() < 2 || tokens_.size() > 5)
      fail(std::string("a ") + what + " line is '[SET] ROW VALUE [ROW VALUE]'");
    for (size_t k = first; k + 1 < tokens_.size(); k += 2)
      apply(row_index(tokens_[k]), number(tokens_[k + 1]));
  }

  void rhs_line() {
    pairs("RHS", [&](int row, double v) { rows_[row].rhs = v; });
  }
  void ranges_line() {
    pairs("RANGES", [&](int row, double v) {
      if (rows_[row].type == 'N') fail("RANGES on the free row '" + rows_[row].name + "'");
      rows_[row].range = v;
      rows_[row].has_range = true;
    });
  }

  void bounds_line() {
    if (tokens_.empty()) return;
    const std::string& t = tokens_[0];
    const bool needs_value = t == "UP" || t == "LO" || t == "FX" || t == "LI" || t == "UI";
    const bool no_value = t == "FR" || t == "MI" || t == "PL";
    const bool bv = t == "BV";
    if (!needs_value && !no_value && !bv) fail("unknown bound type '" + t + "'");
    size_t n_tok = tokens_.size();
    std::string col_name;
    std::string value;
    if (needs_value) {
      if (n_tok != 3 && n_tok != 4) fail("a BOUNDS line is 'TYPE [SET] COLUMN VALUE'");
      col_name = tokens_[n_tok - 2];
      value = tokens_[n_tok - 1];
    } else if (no_value) {
      if (n_tok != 2 && n_tok != 3) fail("a BOUNDS line is 'TYPE [SET] COLUMN'");
      col_name = tokens_[n_tok - 1];
    } else {  // BV: value optional
      if (n_tok < 2 || n_tok > 4) fail("a BOUNDS line is 'BV [SET] COLUMN'");
      col_name = n_tok == 4 ? tokens_[2] : tokens_[n_tok - 1];
      if (n_tok == 3 && col_of_.count(tokens_[2]) == 0) col_name = tokens_[1];
    }
    const int col = col_index(col_name);
    ensure_bounds();
    double& lo = lb_[col];
    double& hi = ub_[col];
    const double v = needs_value ? number(value) : 0.0;
    if (t == "UP" || t == "UI") {
      hi = v;
      // classic MPS rule: a negative upper bound with the default lower bound frees it
      if (v < 0.0 && lo == 0.0 && !lb_set_[col]) lo = -kInf;
    } else if (t == "LO" || t == "LI") {
      lo = v;
      lb_set_[col] = true;
    } else if (t == "FX") {
      lo = hi = v;
      lb_set_[col] = true;
    } else if (t == "FR") {
      lo = -kInf;
      hi = kInf;
    } else if (t == "MI") {
      lo = -kInf;
    } else if (t == "PL") {
      hi = kInf;
    } else {
      lo = 0.0;
      hi = 1.0;
    }
  }

  void ensure_bounds() {
    if (lb_.size() == columns_.size()) return;
    lb_.resize(columns_.size(), 0.0);
    ub_.resize(columns_.size(), kInf);
    lb_set_.resize(columns_.size(), false);
  }

  void quad_line(bool full_matrix) {
    if (tokens_.size() != 3) fail("a QUADOBJ line is 'COLUMN COLUMN VALUE'");
    int i = col_index(tokens_[0]);
    int j = col_index(tokens_[1]);
    const double v = number(tokens_[2]);
    if (std::isinf(v)) fail("infinite quadratic coefficient");
    if (i < j) {
      if (full_matrix) return;  // QMATRIX lists both triangles: keep the lower one
      std::swap(i, j);
    }
    quad_.push_back({i, j, v});
  }

  QpsModel build() {
    ensure_bounds();
    const int n = static_cast<int>(columns_.size());
    std::vector<int> eq_of(rows_.size(), -1), ineq_of(rows_.size(), -1);
    QpsModel m;
    m.name = name_;
    m.columns = columns_;
    for (size_t r = 0; r < rows_.size(); ++r) {
      const RawRow& row = rows_[r];
      if (row.type == 'N') continue;
      if (row.type == 'E' && (!row.has_range || row.range == 0.0)) {
        eq_of[r] = static_cast<int>(m.eq_rows.size());
        m.eq_rows.push_back(row.name);
      } else {
        ineq_of[r] = static_cast<int>(m.ineq_rows.size());
        m.ineq_rows.push_back(row.name);
      }
    }
    const Dimensions d{n, static_cast<int>(m.eq_rows.size()), static_cast<int>(m.ineq_rows.size())};
    m.problem = Problem(d);
    Problem& p = m.problem;
    for (const Entry& e : entries_) {
      if (static_cast<int>(e.row) == objective_row_)
        p.g[e.col] += e.value;
      else if (eq_of[e.row] >= 0)
        p.A_eq(eq_of[e.row], e.col) += e.value;
      else if (ineq_of[e.row] >= 0)
        p.A(ineq_of[e.row], e.col) += e.value;
    }
    for (const Entry& e : quad_) p.H(e.row, e.col) += e.value;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) p.H(i, j) = p.H(j, i);
    m.objective_constant = -rows_[objective_row_].rhs;
    for (size_t r = 0; r < rows_.size(); ++r) {
      const RawRow& row = rows_[r];
      if (eq_of[r] >= 0) {
        if (std::isinf(row.rhs)) fail_at(0, "infinite right-hand side on equality " + row.name);
        p.b_eq[eq_of[r]] = row.rhs;
        continue;
      }
      const int i = ineq_of[r];
      if (i < 0) continue;
      const double R = std::abs(row.range);
      double lo = -kInf, hi = kInf;
      if (row.type == 'L') {
        hi = row.rhs;
        if (row.has_range) lo = row.rhs - R;
      } else if (row.type == 'G') {
        lo = row.rhs;
        if (row.has_range) hi = row.rhs + R;
      } else {  // ranged equality
        lo = row.range > 0 ? row.rhs : row.rhs - R;
        hi = row.range > 0 ? row.rhs + R : row.rhs;
      }
      p.l[i] = lo;
      p.u[i] = hi;
    }
    for (int j = 0; j < n; ++j) {
      p.lb[j] = lb_[j];
      p.ub[j] = ub_[j];
    }
    return m;
  }

  std::istringstream in_;
  std::string source_;
  int line_no_ = 0;
  bool ended_ = false;
  bool maximise_ = false;
  std::string name_;
  std::vector<std::string> tokens_;
  std::vector<RawRow> rows_;
  std::unordered_map<std::string, int> row_of_, col_of_;
  std::vector<std::string> columns_;
  std::vector<Entry> entries_, quad_;
  std::vector<double> lb_, ub_;
  std::vector<bool> lb_set_;
  int objective_row_ = -1;
};

std::string num(double v) {
  if (v == kInf) return "1e30";
  if (v == -kInf) return "-1e30";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string name_or(const std::vector<std::string>& names, int i, const char* prefix) {
  if (i < static_cast<int>(names.size()) && !names[i].empty()) return names[i];
  return prefix + std::to_string(i);
}

}  // namespace

QpsModel parse_qps(const std::string& text, const std::string& source) {
  return Parser(text, source).parse();
}

QpsModel read_qps(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw QpsError(path + ":0: cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_qps(ss.str(), path);
}

std::string format_qps(const QpsModel& m) {
  const Problem& p = m.problem;
  const Dimensions d = p.dimensions();
  std::vector<std::string> col(d.n), eq(d.n_eq), ineq(d.n_ineq);
  for (int j = 0; j < d.n; ++j) col[j] = name_or(m.columns, j, "x");
  for (int i = 0; i < d.n_eq; ++i) eq[i] = name_or(m.eq_rows, i, "e");
  for (int i = 0; i < d.n_ineq; ++i) ineq[i] = name_or(m.ineq_rows, i, "r");
  std::ostringstream o;
  o << "NAME " << (m.name.empty() ? "CORNICHE" : m.name) << "\nROWS\n N obj\n";
  for (int i = 0; i < d.n_eq; ++i) o << " E " << eq[i] << "\n";
  // an inequality is written as G l (ranged to u) or L u; a free row as G -1e30
  auto ineq_type = [&](int i) { return std::isinf(p.l[i]) && !std::isinf(p.u[i]) ? 'L' : 'G'; };
  for (int i = 0; i < d.n_ineq; ++i) o << " " << ineq_type(i) << " " << ineq[i] << "\n";
  o << "COLUMNS\n";
  for (int j = 0; j < d.n; ++j) {
    bool any = false;
    if (p.g[j] != 0.0) o << " " << col[j] << " obj " << num(p.g[j]) << "\n", any = true;
    for (int i = 0; i < d.n_eq; ++i)
      if (p.A_eq(i, j) != 0.0)
        o << " " << col[j] << " " << eq[i] << " " << num(p.A_eq(i, j)) << "\n", any = true;
    for (int i = 0; i < d.n_ineq; ++i)
      if (p.A(i, j) != 0.0)
        o << " " << col[j] << " " << ineq[i] << " " << num(p.A(i, j)) << "\n", any = true;
    if (!any) o << " " << col[j] << " obj 0\n";
  }
  o << "RHS\n";
  if (m.objective_constant != 0.0) o << " rhs obj " << num(-m.objective_constant) << "\n";
  for (int i = 0; i < d.n_eq; ++i)
    if (p.b_eq[i] != 0.0) o << " rhs " << eq[i] << " " << num(p.b_eq[i]) << "\n";
  for (int i = 0; i < d.n_ineq; ++i) {
    const double rhs = ineq_type(i) == 'L' ? p.u[i] : p.l[i];
    if (rhs != 0.0) o << " rhs " << ineq[i] << " " << num(rhs) << "\n";
  }
  o << "RANGES\n";
  for (int i = 0; i < d.n_ineq; ++i)
    if (!std::isinf(p.l[i]) && !std::isinf(p.u[i]))
      o << " rng " << ineq[i] << " " << num(p.u[i] - p.l[i]) << "\n";
  o << "BOUNDS\n";
  for (int j = 0; j < d.n; ++j) {
    const double lo = p.lb[j], hi = p.ub[j];
    if (lo == hi) {
      o << " FX bnd " << col[j] << " " << num(lo) << "\n";
      continue;
    }
    if (std::isinf(lo) && std::isinf(hi)) {
      o << " FR bnd " << col[j] << "\n";
      continue;
    }
    if (std::isinf(lo))
      o << " MI bnd " << col[j] << "\n";
    else if (lo != 0.0)
      o << " LO bnd " << col[j] << " " << num(lo) << "\n";
    if (!std::isinf(hi)) o << " UP bnd " << col[j] << " " << num(hi) << "\n";
  }
  o << "QUADOBJ\n";
  for (int j = 0; j < d.n; ++j)
    for (int i = j; i < d.n; ++i)
      if (p.H(i, j) != 0.0) o << " " << col[i] << " " << col[j] << " " << num(p.H(i, j)) << "\n";
  o << "ENDATA\n";
  return o.str();
}

void write_qps(const std::string& path, const QpsModel& model) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw QpsError(path + ":0: cannot open file for writing");
  f << format_qps(model);
  if (!f) throw QpsError(path + ":0: write failed");
}

}  // namespace corniche::qp
