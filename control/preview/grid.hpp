// The sample grid of the preview window: K samples of varying duration whose boundaries include
// every contact change, mass change and external-wrench start/end inside the window.
#pragma once

#include <vector>

#include "control/preview/schedule.hpp"

namespace corniche::preview {

/// Workspace of build_grid, sized once for K samples.
struct GridWorkspace {
  explicit GridWorkspace(int samples);
  std::vector<double> breaks;  ///< capacity K + 1: sorted event times inside the window
  std::vector<int> count;      ///< samples per segment
};

/// Writes the K+1 boundaries t_0 = t … t_K into `times` (capacity ≥ K+1, resized, no
/// allocation). Each segment between events gets at least one sample; the remaining samples
/// go one by one to the segment with the longest samples. If the window holds more than K−1
/// events, it is shortened to end at the K-th segment. Returns the window end t_K.
double build_grid(const Schedule& schedule, double t, double horizon, int samples,
                  GridWorkspace& ws, std::vector<double>& times);

}  // namespace corniche::preview
