// The journal: every applied command with the tick it took effect at, so that `--replay`
// re-applies them at the same ticks and reproduces the run bit for bit.
//
// Format: JSON lines. Line 1 is the header {"corniche_journal": 1, "robot", "scene", "dt",
// "joint_mode"} and,
// when the run had one, "controller" (the whole-body configuration as a controller file);
// then one {"tick": T, "command": {...}} per applied command (command_json.hpp), in order;
// the last line {"end_tick": T, "state_hash": "<16 hex>"} is written at a clean exit.
// A tick counts physics steps since the server started (it does not restart at a reset).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "server/core/command.hpp"

namespace corniche::core {

/// The fixed part of a run that a replay must match.
struct JournalHeader {
  std::string robot;  ///< robot description file
  std::string scene;  ///< scene file
  double dt = 0.001;
  /// The whole-body controller's configuration (write_controller_config text); "" when the run
  /// recorded none (a journal of an older server, or the hold brain).
  std::string controller;
  /// How Bullet drives the joints (--joint-mode): "pd" or "torque"; "pd" for older journals.
  std::string joint_mode = "pd";
};

/// One applied command.
struct JournalEntry {
  std::uint64_t tick = 0;
  Command command;
};

/// A journal read back.
struct Journal {
  JournalHeader header;
  std::vector<JournalEntry> entries;
  std::optional<std::uint64_t> end_tick;
  std::optional<std::string> state_hash;
};

/// Appends to a journal file, flushing each line (a crash keeps what was applied).
class JournalWriter {
 public:
  /// Creates (truncates) the file and writes the header; throws std::runtime_error naming it.
  JournalWriter(const std::filesystem::path& file, const JournalHeader& header);
  /// Records a command applied at `tick`.
  void record(std::uint64_t tick, const Command& c);
  /// Records the end of the run.
  void finish(std::uint64_t end_tick, const std::string& state_hash);

 private:
  std::ofstream out_;
  std::filesystem::path file_;
};

/// Reads a journal; throws std::runtime_error naming the file, the line and the reason.
Journal read_journal(const std::filesystem::path& file);

/// True if the command changes the simulated trajectory (pause, resume, step and set_clock only
/// change the pacing, so a replay skips them).
bool affects_trajectory(CommandKind k);

}  // namespace corniche::core
