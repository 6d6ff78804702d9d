// Static stability of a stance at its reference CoM: is there a wrench of its contacts,
// within (9)–(11), that balances gravity with the CoM at the reference (zero momentum rate)?
// A small QP (6 variables per contact, 6 equalities), sized once.
#pragma once

#include "control/preview/schedule.hpp"
#include "control/qp/solver.hpp"

namespace corniche::preview {

/// Workspace of the static check, sized for `max_contacts` contacts of `max_edges` edges.
class StaticCheck {
 public:
  StaticCheck(int max_contacts, int max_edges, const qp::Settings& settings);
  /// True when the contacts of `phase` can hold `mass` at `phase.com` (never allocates).
  bool holds(const Schedule& schedule, const Phase& phase, double mass);

 private:
  int S_, E_;
  qp::Problem problem_;
  qp::Solver solver_;
};

}  // namespace corniche::preview
