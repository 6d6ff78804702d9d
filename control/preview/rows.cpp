#include "control/preview/rows.hpp"

namespace corniche::preview {

void write_contact_rows(const ContactModel& c, int col, int row, Eigen::MatrixXd& A,
                        Eigen::VectorXd& l, Eigen::VectorXd& u, Eigen::VectorXd& lb) {
  lb(col + 2) = 0.0;  // (9) unilateral normal force
  // (10) |f̃x| ≤ μ f̃z and |f̃y| ≤ μ f̃z, 4-sided pyramid
  for (int axis = 0; axis < 2; ++axis) {
    for (int side = 0; side < 2; ++side) {
      const int r = row + 2 * axis + side;
      A(r, col + axis) = side == 0 ? 1.0 : -1.0;
      A(r, col + 2) = -c.friction;
      u(r) = 0.0;
    }
  }
  // (11) CoP inside the polygon, edge by edge: coeffs · (l̃x, l̃y, f̃z) ≥ 0
  for (int e = 0; e < c.num_edges; ++e) {
    const int r = row + 4 + e;
    A(r, col + 3) = c.cop[e].x();
    A(r, col + 4) = c.cop[e].y();
    A(r, col + 2) = c.cop[e].z();
    l(r) = 0.0;
  }
}

}  // namespace corniche::preview
