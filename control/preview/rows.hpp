// The rows of constraints (9)–(11) for one contact's local wrench (f̃, l̃), shared by the
// preview QP and the static-stance check.
#pragma once

#include <Eigen/Core>

#include "control/preview/schedule.hpp"

namespace corniche::preview {

/// Writes (9) as the bound lb(col+2) = 0, (10) as 4 rows and (11) as one row per polygon edge
/// starting at `row` of (A, l, u); `col` is the first of the contact's 6 variables. Rows beyond
/// the polygon's edges are left untouched (the caller keeps them zero and unbounded).
void write_contact_rows(const ContactModel& c, int col, int row, Eigen::MatrixXd& A,
                        Eigen::VectorXd& l, Eigen::VectorXd& u, Eigen::VectorXd& lb);

}  // namespace corniche::preview
