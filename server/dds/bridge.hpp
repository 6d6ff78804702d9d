// The server's DDS side: publishes the latest snapshots (state, ROS 2 joint states), the
// stance sequence and the plan when they change, and the events; takes commands addressed to
// this instance, submits them to the shared command queue and writes each reply.
//
// Two threads: one follows the snapshot buffer and publishes, one waits on the command reader.
// Neither can stall the simulation (the buffer and the queue never block their writer).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "proto/dds.hpp"
#include "server/core/command.hpp"
#include "server/core/event.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::dds {

struct BridgeOptions {
  std::string instance = "corniche";  ///< partition "corniche.<instance>" (proto/dds.hpp)
  dds_domainid_t domain = 0;
  bool joint_states = true;           ///< publish rt/joint_states
  double joint_state_rate_hz = 50.0;  ///< in sim time
};

/// Counters, for tests and benchmarks.
struct BridgeStats {
  std::uint64_t states = 0, stance_sequences = 0, plans = 0, events = 0, commands = 0, replies = 0,
                write_errors = 0;
};

class Bridge {
 public:
  /// Creates the participant and every endpoint (throws proto::DdsError) and starts the two
  /// threads. The three references must outlive the bridge.
  Bridge(BridgeOptions options, core::SnapshotBuffer& snapshots, core::CommandQueue& commands,
         core::EventLog& events);
  /// Stops the threads; the participant and its endpoints are deleted.
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  BridgeStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corniche::dds
