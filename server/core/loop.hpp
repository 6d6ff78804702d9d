// The simulation loop: one thread owns the world (plant + brain), applies queued commands
// between steps (stamping each with its tick), paces the steps by the clock mode, publishes
// snapshots and events, writes the journal, and collects the run's figures.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "server/core/command.hpp"
#include "server/core/event.hpp"
#include "server/core/journal.hpp"
#include "server/core/snapshot.hpp"
#include "server/core/world.hpp"

namespace corniche::core {

/// How the loop runs.
struct LoopConfig {
  ClockMode clock = ClockMode::Realtime;
  double state_rate_hz = 100.0;  ///< snapshots per second of sim time (capped at 1/dt)
  double duration_s = 0.0;       ///< > 0: stop after this much sim time (counted in ticks)
  bool until_done = false;       ///< stop when the sequence completes, the brain fails or a fall
  std::optional<std::uint64_t> end_tick;  ///< stop at this tick (a replay)
  std::filesystem::path journal;          ///< empty: no journal
  std::string robot_file;                 ///< named in the journal header
  std::string controller_text;            ///< the journal header's "controller" ("" = none)
  std::string joint_mode = "pd";          ///< the journal header's "joint_mode" (--joint-mode)
  /// Non-empty: one CSV row per step while the brain has a plan and L̇z values (Fig. 5):
  /// t,lz_dot_wholebody,lz_dot_preview,stance,held (held: scene object index, -1 if none).
  std::filesystem::path lz_csv;
  double fall_height_ratio = 0.5;  ///< a fall: the base below this fraction of its initial height
  /// A fall too: a link without a contact surface pressed by the environment with this much
  /// normal force, N (tests/closed_loop's kTouchForce).
  double touch_force = 20.0;
};

/// The run's figures (the `--report` file, see report.hpp).
struct RunResult {
  bool completed = false;  ///< the brain finished the stance sequence
  bool fell = false;
  bool failed = false;  ///< the brain gave up
  std::string failure;
  std::string fall_reason;  ///< why the run counts as fallen ("" if it did not)
  double sim_time_s = 0.0;  ///< since the last reset
  std::uint64_t ticks = 0;  ///< physics steps since start
  double wall_s = 0.0;
  double realtime_factor = 0.0;  ///< ticks * dt / wall time
  double com_rms_m = 0.0;        ///< RMS of measured minus planned CoM (0 without a plan)
  /// Share of loaded contact-steps outside the friction cone or the CoP polygon.
  double friction_violation_ratio = 0.0;
  BrainTimings timings;
  std::string state_hash;  ///< hash of the final state (16 hex digits)
  std::string stop_reason;
};

/// A 64-bit FNV-1a hash of the plant state (q, dq, base, objects), as 16 hex digits.
std::string state_hash(const PlantState& s);

class Loop {
 public:
  /// Builds the world for `scene_file` with `factory` (throws what the factory throws).
  Loop(LoopConfig config, WorldFactory factory, const std::filesystem::path& scene_file);
  ~Loop();
  Loop(const Loop&) = delete;
  Loop& operator=(const Loop&) = delete;

  /// Where every command source submits (DDS, HTTP, tests).
  CommandQueue& commands() { return queue_; }
  /// The latest snapshot for readers.
  SnapshotBuffer& snapshots() { return snapshots_; }
  /// Events for readers.
  EventLog& events() { return events_; }

  /// Commands to re-apply at their ticks (a replay); call before start()/run(). Entries that do
  /// not affect the trajectory (pause, step, clock) are skipped.
  void schedule(std::vector<JournalEntry> entries);

  /// Runs the loop in the calling thread until a stop condition or request_stop().
  RunResult run();
  /// Runs the loop on its own thread.
  void start();
  /// Asks the loop to stop after the current step (any thread).
  void request_stop();
  /// Waits for the loop thread started by start() and returns its result.
  RunResult wait();
  /// True once the loop has returned.
  bool finished() const { return finished_.load(); }

 private:
  struct Impl;
  CommandQueue queue_;
  SnapshotBuffer snapshots_;
  EventLog events_;
  RunResult result_;
  std::atomic<bool> finished_{false};
  std::unique_ptr<Impl> impl_;  // after the members it uses while being built
  std::thread thread_;
};

}  // namespace corniche::core
