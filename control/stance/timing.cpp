#include "control/stance/timing.hpp"

#include <algorithm>
#include <cmath>

namespace corniche::stance {

const char* TimingParameters::check() const {
  if (!(v0_distance > 0.0) || !(v0_length > 0.0)) return "v0 must be > 0";
  if (!(kappa > 0.0)) return "kappa must be > 0";
  if (!(tau >= 0.0)) return "tau must be >= 0";
  if (!(alpha_squared > tau * tau)) return "alpha must exceed tau (alpha^2 > tau^2)";
  if (!(min_duration >= 0.0)) return "min_duration must be >= 0";
  return "";
}

double transition_duration(const TimingParameters& p, double t_nu, double distance, double v0) {
  const double alpha = std::sqrt(p.alpha_squared);
  const double slow_down = 1.0 - std::pow(std::min(std::max(t_nu, 0.0), p.tau) / alpha, p.kappa);
  return std::max(p.min_duration, distance / v0 * slow_down);
}

}  // namespace corniche::stance
