#include "server/core/snapshot.hpp"

#include <algorithm>
#include <atomic>

namespace corniche::core {

SnapshotPool::SnapshotPool(std::size_t size) {
  pool_.reserve(std::max<std::size_t>(size, 2) * 2);  // room to grow once without moving
  for (std::size_t i = 0; i < std::max<std::size_t>(size, 2); ++i)
    pool_.push_back(std::make_shared<Snapshot>());
}

std::shared_ptr<Snapshot> SnapshotPool::acquire() {
  for (std::size_t k = 0; k < pool_.size(); ++k) {
    const std::size_t i = (next_ + k) % pool_.size();
    // Only the pool owns it: no reader holds it, and none can get it (it is not the latest,
    // which the buffer holds). The fence orders the readers' last uses before our writes.
    if (pool_[i].use_count() == 1) {
      std::atomic_thread_fence(std::memory_order_acquire);
      next_ = (i + 1) % pool_.size();
      return pool_[i];
    }
  }
  pool_.push_back(std::make_shared<Snapshot>());  // every one held: grow (allocates)
  next_ = 0;
  return pool_.back();
}

void SnapshotBuffer::publish(std::shared_ptr<const Snapshot> s) {
  std::shared_ptr<const Snapshot> old;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    old = std::move(latest_);  // released outside the lock: a last reference may free memory
    latest_ = std::move(s);
    ++generation_;
  }
  changed_.notify_all();
}

std::shared_ptr<const Snapshot> SnapshotBuffer::latest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return latest_;
}

std::uint64_t SnapshotBuffer::generation() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return generation_;
}

std::shared_ptr<const Snapshot> SnapshotBuffer::wait_newer(
    std::uint64_t& generation, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || generation_ > generation; });
  generation = generation_;
  return latest_;
}

void SnapshotBuffer::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool SnapshotBuffer::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

}  // namespace corniche::core
