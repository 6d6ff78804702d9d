#include "server/core/journal.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "server/core/command_json.hpp"

namespace corniche::core {

JournalWriter::JournalWriter(const std::filesystem::path& file, const JournalHeader& header)
    : out_(file, std::ios::trunc), file_(file) {
  if (!out_) throw std::runtime_error(file.string() + ": cannot write the journal");
  nlohmann::json h{
      {"corniche_journal", 1}, {"robot", header.robot}, {"scene", header.scene}, {"dt", header.dt}};
  if (!header.controller.empty()) h["controller"] = header.controller;
  h["joint_mode"] = header.joint_mode;
  out_ << h.dump() << '\n' << std::flush;
}

void JournalWriter::record(std::uint64_t tick, const Command& c) {
  out_ << nlohmann::json{{"tick", tick}, {"command", to_json(c)}}.dump() << '\n' << std::flush;
}

void JournalWriter::finish(std::uint64_t end_tick, const std::string& state_hash) {
  out_ << nlohmann::json{{"end_tick", end_tick}, {"state_hash", state_hash}}.dump() << '\n'
       << std::flush;
}

Journal read_journal(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the journal");
  Journal j;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(n) + ": ";
    nlohmann::json v;
    try {
      v = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(where + "not JSON: " + e.what());
    }
    try {
      if (n == 1) {
        if (!v.contains("corniche_journal")) {
          throw std::runtime_error("corniche_journal: missing (not a journal)");
        }
        j.header.robot = v.value("robot", "");
        j.header.scene = v.value("scene", "");
        j.header.dt = v.value("dt", 0.001);
        j.header.controller = v.value("controller", "");
        j.header.joint_mode = v.value("joint_mode", "pd");
        if (j.header.joint_mode != "pd" && j.header.joint_mode != "torque") {
          throw std::runtime_error("joint_mode: '" + j.header.joint_mode +
                                   "' is neither pd nor torque");
        }
      } else if (v.contains("end_tick")) {
        j.end_tick = v["end_tick"].get<std::uint64_t>();
        j.state_hash = v.value("state_hash", "");
      } else {
        if (!v.contains("tick") || !v.contains("command")) {
          throw std::runtime_error("tick/command: missing");
        }
        JournalEntry e;
        e.tick = v["tick"].get<std::uint64_t>();
        e.command = command_from_json(v["command"]);
        if (!j.entries.empty() && e.tick < j.entries.back().tick) {
          throw std::runtime_error("tick: goes backwards");
        }
        j.entries.push_back(std::move(e));
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(where + e.what());
    }
  }
  if (n == 0) throw std::runtime_error(file.string() + ": empty journal");
  return j;
}

bool affects_trajectory(CommandKind k) {
  return k != CommandKind::Pause && k != CommandKind::Resume && k != CommandKind::Step &&
         k != CommandKind::SetClock;
}

}  // namespace corniche::core
