#include "server/core/event.hpp"

#include <array>

namespace corniche::core {

const char* to_string(EventKind k) {
  static constexpr std::array<const char*, 12> kNames = {
      "stance_reached",  "contact_made",    "contact_broken", "object_picked",
      "object_released", "plan_infeasible", "fall_detected",  "sequence_done",
      "paused",          "resumed",         "reset",          "scene_loaded"};
  return kNames.at(static_cast<std::size_t>(k));
}

std::uint64_t EventLog::push(Event e) {
  std::lock_guard<std::mutex> lock(mutex_);
  e.seq = next_++;
  ring_.push_back(std::move(e));
  if (ring_.size() > capacity_) ring_.pop_front();
  return next_ - 1;
}

std::size_t EventLog::since(std::uint64_t& cursor, std::vector<Event>& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const Event& e : ring_) {
    if (e.seq < cursor) continue;
    out.push_back(e);
    ++n;
  }
  cursor = next_;
  return n;
}

std::uint64_t EventLog::next_seq() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return next_;
}

}  // namespace corniche::core
