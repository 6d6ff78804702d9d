#include "control/preview/grid.hpp"

#include <algorithm>

namespace corniche::preview {
namespace {

constexpr double kMerge = 1e-6;  // events closer than this are one boundary, s

// Inserts `e` into the sorted, bounded list of the earliest event times.
void add_event(std::vector<double>& breaks, std::size_t capacity, double e) {
  auto it = std::lower_bound(breaks.begin(), breaks.end(), e);
  if (it != breaks.end() && *it - e < kMerge) return;
  if (it != breaks.begin() && e - *(it - 1) < kMerge) return;
  if (breaks.size() == capacity) {
    if (it == breaks.end()) return;
    breaks.pop_back();
    it = std::lower_bound(breaks.begin(), breaks.end(), e);
  }
  breaks.insert(it, e);  // within capacity: no allocation
}

}  // namespace

GridWorkspace::GridWorkspace(int samples) {
  breaks.reserve(samples + 1);
  count.reserve(samples + 1);
}

double build_grid(const Schedule& s, double t, double horizon, int K, GridWorkspace& ws,
                  std::vector<double>& times) {
  double end = t + horizon;
  ws.breaks.clear();
  const std::size_t cap = static_cast<std::size_t>(K);  // K − 1 inner events + one spare
  auto consider = [&](double e) {
    if (e > t + kMerge && e < end - kMerge) add_event(ws.breaks, cap, e);
  };
  for (const Phase& p : s.phases) consider(p.begin);
  for (const MassChange& m : s.mass_changes) consider(m.time);
  for (const ExternalWrench& e : s.external) consider(e.begin), consider(e.end);
  // More events than samples: end the window at the K-th segment's end.
  if (static_cast<int>(ws.breaks.size()) > K - 1) {
    end = ws.breaks[K - 1];
    ws.breaks.resize(K - 1);
  }
  const int segments = static_cast<int>(ws.breaks.size()) + 1;
  auto seg_begin = [&](int i) { return i == 0 ? t : ws.breaks[i - 1]; };
  auto seg_end = [&](int i) { return i == segments - 1 ? end : ws.breaks[i]; };
  ws.count.assign(segments, 1);
  for (int extra = K - segments; extra > 0; --extra) {
    int best = 0;
    double longest = -1.0;
    for (int i = 0; i < segments; ++i) {
      const double d = (seg_end(i) - seg_begin(i)) / ws.count[i];
      if (d > longest) longest = d, best = i;
    }
    ++ws.count[best];
  }
  times.clear();
  for (int i = 0; i < segments; ++i) {
    const double a = seg_begin(i), b = seg_end(i);
    for (int j = 0; j < ws.count[i]; ++j) times.push_back(a + (b - a) * j / ws.count[i]);
  }
  times.push_back(end);
  return end;
}

}  // namespace corniche::preview
