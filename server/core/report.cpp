#include "server/core/report.hpp"

#include <fstream>
#include <stdexcept>

namespace corniche::core {

nlohmann::json report_json(const RunResult& r, const nlohmann::json& extra) {
  nlohmann::json j{{"completed", r.completed},
                   {"fell", r.fell},
                   {"fall_reason", r.fall_reason},
                   {"sim_time_s", r.sim_time_s},
                   {"com_rms_m", r.com_rms_m},
                   {"friction_violation_ratio", r.friction_violation_ratio},
                   {"wbc_ms_median", r.timings.wbc_ms_median},
                   {"wbc_ms_p99", r.timings.wbc_ms_p99},
                   {"preview_ms_median", r.timings.preview_ms_median},
                   {"realtime_factor", r.realtime_factor},
                   {"failed", r.failed},
                   {"failure", r.failure},
                   {"ticks", r.ticks},
                   {"wbc_cycles", r.timings.wbc_cycles},
                   {"preview_replans", r.timings.preview_replans},
                   {"wall_s", r.wall_s},
                   {"state_hash", r.state_hash},
                   {"stop_reason", r.stop_reason}};
  if (extra.is_object())
    for (const auto& [key, value] : extra.items()) j[key] = value;
  return j;
}

void write_report(const std::filesystem::path& file, const RunResult& r,
                  const nlohmann::json& extra) {
  std::ofstream out(file, std::ios::trunc);
  if (!out) throw std::runtime_error(file.string() + ": cannot write the report");
  out << report_json(r, extra).dump(2) << '\n';
  if (!out) throw std::runtime_error(file.string() + ": write failed");
}

}  // namespace corniche::core
