// The state-dependent checks and the effect of stance-sequence edits (insert, update, delete,
// move one contact, change a transition's timing), shared by every brain: an edit either gives
// the new sequence or a rejection naming the field, and never touches the current one.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "control/scene/scene.hpp"
#include "server/core/command.hpp"

namespace corniche::core {

/// What an edit is checked against.
struct EditContext {
  const scene::Scene* scene = nullptr;                       ///< terrain and objects
  const std::vector<std::string>* robot_surfaces = nullptr;  ///< robot description surfaces
  const std::vector<scene::Stance>* stances = nullptr;       ///< the sequence in force
  /// Stances with index < first_editable are executed or in progress (locked).
  int first_editable = 1;
  /// A contact pose must lie within this distance of its environment surface, m.
  double surface_tolerance = 0.02;
  /// Kinematic feasibility screen: two contacts of one stance farther apart than this, m, or one
  /// robot surface moving farther than `max_stride` between consecutive stances, cannot be
  /// planned (the preview's own check runs in the controller, when it has one).
  double max_contact_span = 1.6;
  double max_stride = 1.2;
};

/// The outcome of an edit: the new sequence, or a rejection.
struct EditResult {
  std::optional<Reply> rejection;
  std::vector<scene::Stance> stances;  ///< the edited sequence when accepted
  int index = -1;                      ///< the stance created, changed or removed
  /// Lowest stance index at which the edited sequence differs from the current one (a moved
  /// contact moves with the stances that hold it unchanged, from the one that makes it).
  int first_changed = -1;
};

/// True for the command kinds handled here.
bool is_stance_edit(CommandKind k);

/// Resolves the stance a command addresses (stance_index, else stance_label) in `stances`;
/// -1 if none.
int resolve_stance(const Command& c, const std::vector<scene::Stance>& stances);

/// Checks `c` against `ctx` and computes the edited sequence (c.kind must be a stance edit).
/// MoveContact moves the placement: every consecutive stance holding that contact unchanged,
/// from the stance that makes it to the last that holds it (rejected when that run starts at
/// a locked stance); any edit is rejected if it makes a transition change several contacts.
EditResult edit_stances(const Command& c, const EditContext& ctx);

/// Checks one stance (names, contact on its surface, span) as it would appear at `index`;
/// `field` prefixes the field names in the rejection.
std::optional<Reply> check_stance(const Command& c, const scene::Stance& s, const EditContext& ctx,
                                  const std::string& field);

}  // namespace corniche::core
