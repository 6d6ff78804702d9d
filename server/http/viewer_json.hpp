// The JSON messages the viewer streams: state, plan, stances and events (see PROTOCOL.md).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "server/core/event.hpp"
#include "server/core/snapshot.hpp"

namespace corniche::http {

/// Values derived from consecutive snapshots and the plan, sent along with the state.
struct StateExtras {
  std::optional<Eigen::Vector3d> com_plan;  ///< (3) planned CoM at the snapshot's time
  std::optional<double> ldot_z_wholebody;   ///< d/dt of the measured L_z about the CoM, N m
  std::optional<double> ldot_z_preview;     ///< d/dt of the preview's L_z at that time, N m
};

/// The "state" message of one snapshot.
nlohmann::json state_to_json(const core::Snapshot& s, const StateExtras& extras);
/// The "plan" message: samples as parallel arrays t, com (n x 3), l_z, ldot_z.
nlohmann::json plan_to_json(const core::PlanView& plan);
/// The "stances" message: the sequence with the status of each stance.
nlohmann::json stances_to_json(const core::StanceSequenceView& seq);
/// The "event" message of one event.
nlohmann::json event_to_json(const core::Event& e);

/// Planned CoM and preview L̇z at time t, interpolated between the bracketing samples; empty
/// outside the plan's time span.
void plan_at(const core::PlanView& plan, double t, StateExtras& out);

}  // namespace corniche::http
