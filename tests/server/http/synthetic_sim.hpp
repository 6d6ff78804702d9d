// A stand-in for the simulation thread in HTTP/viewer tests and the browser test server: it
// publishes plausible snapshots (swaying CoM, a plan ahead of it, two foot contacts carrying the
// weight, a box to carry) and answers commands from the real core::CommandQueue.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "server/core/command.hpp"
#include "server/core/event.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::http::testing {

/// Snapshot of a made-up robot at time t (all fields filled), with the given sequence.
std::shared_ptr<core::Snapshot> synthetic_snapshot(
    std::uint64_t step, double dt, std::shared_ptr<const core::StanceSequenceView> stances,
    std::shared_ptr<const scene::Scene> scene);

/// A two-stance sequence on the scene's ground.
std::shared_ptr<const core::StanceSequenceView> synthetic_stances(std::uint32_t revision);

/// The "carry" scene: a ground plane, a step and a pickable box.
std::shared_ptr<const scene::Scene> synthetic_scene();

/// The fake simulation thread.
class SyntheticSim {
 public:
  /// Starts publishing into `buffer` (paced: `steps_per_tick` steps every millisecond tick).
  SyntheticSim(core::SnapshotBuffer& buffer, core::CommandQueue& queue, core::EventLog* events,
               int steps_per_tick = 1);
  ~SyntheticSim();
  SyntheticSim(const SyntheticSim&) = delete;
  SyntheticSim& operator=(const SyntheticSim&) = delete;

  /// Steps simulated so far (since start, across resets).
  std::uint64_t total_steps() const { return total_steps_; }

 private:
  void run();
  core::Reply apply(const core::Command& c);

  core::SnapshotBuffer& buffer_;
  core::CommandQueue& queue_;
  core::EventLog* events_;
  int steps_per_tick_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> total_steps_{0};
  std::uint64_t step_ = 0;
  bool paused_ = false;
  std::uint32_t pending_steps_ = 0;
  std::string held_;
  std::shared_ptr<const scene::Scene> scene_;
  std::shared_ptr<const core::StanceSequenceView> stances_;
  std::thread thread_;
};

}  // namespace corniche::http::testing
