// Discrete events of the run (stance reached, contact made, fall, ...) and the bounded log the
// simulation thread appends to and readers (DDS, HTTP) follow with their own cursor.
#pragma once

#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

namespace corniche::core {

/// What happened. Order matches `corniche_msg_EventKind` in the IDL.
enum class EventKind {
  StanceReached,
  ContactMade,
  ContactBroken,
  ObjectPicked,
  ObjectReleased,
  PlanInfeasible,
  FallDetected,
  SequenceDone,
  Paused,
  Resumed,
  Reset,
  SceneLoaded,
};

/// Lowercase name, e.g. "stance_reached".
const char* to_string(EventKind k);

/// One event.
struct Event {
  std::uint64_t seq = 0;  ///< position in the log, from 0 (assigned by EventLog::push)
  std::uint64_t step = 0;
  double sim_time = 0.0;
  EventKind kind = EventKind::StanceReached;
  int stance = -1;      ///< stance index where relevant
  std::string subject;  ///< surface or object name where relevant
  std::string message;
};

/// The last `capacity` events. One writer, any readers; thread-safe.
class EventLog {
 public:
  explicit EventLog(std::size_t capacity = 1024) : capacity_(capacity) {}

  /// Appends `e`, numbering it; returns its seq.
  std::uint64_t push(Event e);

  /// Appends to `out` every retained event with seq >= cursor and moves the cursor past them;
  /// returns how many (events dropped from the ring before being read are skipped).
  std::size_t since(std::uint64_t& cursor, std::vector<Event>& out) const;

  /// The seq the next event will get.
  std::uint64_t next_seq() const;

 private:
  mutable std::mutex mutex_;
  std::deque<Event> ring_;
  std::size_t capacity_;
  std::uint64_t next_ = 0;
};

}  // namespace corniche::core
