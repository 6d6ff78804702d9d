// A preallocated ring of per-cycle durations (ms) with median / percentile queries.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace corniche::wholebody {

/// Fixed-capacity ring of the latest samples; push() never allocates.
class TimingRing {
 public:
  /// Keeps the latest `capacity` samples (allocated here, once).
  explicit TimingRing(std::size_t capacity = 1 << 16) : data_(capacity, 0.0) {}

  /// Records one sample (ms).
  void push(double ms) {
    data_[next_] = ms;
    next_ = (next_ + 1) % data_.size();
    if (size_ < data_.size()) ++size_;
    ++total_;
    sum_ += ms;
  }
  /// Number of samples held (≤ capacity).
  std::size_t size() const { return size_; }
  /// Number of samples ever pushed.
  std::size_t total() const { return total_; }
  /// Sum of every sample ever pushed (ms): with total(), the mean cost per cycle.
  double sum() const { return sum_; }
  /// The p-quantile (p in [0, 1]) of the held samples, 0 when empty. Allocates: not for the cycle.
  double quantile(double p) const {
    if (size_ == 0) return 0.0;
    std::vector<double> s(data_.begin(), data_.begin() + static_cast<long>(size_));
    const std::size_t k = std::min(size_ - 1, static_cast<std::size_t>(p * (size_ - 1) + 0.5));
    std::nth_element(s.begin(), s.begin() + static_cast<long>(k), s.end());
    return s[k];
  }
  /// Median of the held samples.
  double median() const { return quantile(0.5); }
  void clear() {
    size_ = next_ = total_ = 0;
    sum_ = 0.0;
  }

 private:
  std::vector<double> data_;
  std::size_t next_ = 0, size_ = 0, total_ = 0;
  double sum_ = 0.0;
};

}  // namespace corniche::wholebody
