// The `--report FILE.json` of a run (field names shared with the whole-body acceptance runs).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "server/core/loop.hpp"

namespace corniche::core {

/// {completed, fell, sim_time_s, com_rms_m, friction_violation_ratio, wbc_ms_median,
///  wbc_ms_p99, preview_ms_median, realtime_factor} plus failed, failure, ticks, wall_s,
///  wbc_cycles, preview_replans, state_hash and stop_reason, then the keys of `extra` (a JSON
///  object or null: the run's configuration, e.g. "controller").
nlohmann::json report_json(const RunResult& r, const nlohmann::json& extra = nullptr);

/// Writes report_json(r, extra) to `file`; throws std::runtime_error naming it.
void write_report(const std::filesystem::path& file, const RunResult& r,
                  const nlohmann::json& extra = nullptr);

}  // namespace corniche::core
