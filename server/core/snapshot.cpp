#include "server/core/snapshot.hpp"

namespace corniche::core {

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
