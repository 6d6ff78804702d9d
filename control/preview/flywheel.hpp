// The flywheel model of eqs. (12)–(14) for one sample, projected on the frame W.
//
// State x = [m r1, m ṙ1, m r2, m ṙ2, L1, L2] (eq. 13); controls u = the local wrenches
// (f̃, l̃) of the active contacts (eq. 6), held constant over the sample. With the force sum
// along w3 prescribed (eq. 3) and the w3 coordinate r3(t) following from it, eqs. (1)–(2)
// projected on w1, w2 are linear in (x, u) and are integrated exactly over the sample:
// x⁺ = A x + B u + C. See control/preview/README.md for the derivation.
#pragma once

#include <Eigen/Core>

#include "control/preview/schedule.hpp"

namespace corniche::preview {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Everything known about one sample before the QP (W coordinates).
struct SampleKnowns {
  double duration = 0.0;                ///< T_k, s
  double mass = 0.0;                    ///< m_k, kg
  double r3 = 0.0, v3 = 0.0, a3 = 0.0;  ///< w3 coordinate, velocity at t_k; its acceleration
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();    ///< (3) g in W
  Eigen::Vector3d ext_force = Eigen::Vector3d::Zero();  ///< (3) known external force in W
  /// (3) known external moment about the W origin: p_e × f_e + l_e (W)
  Eigen::Vector3d ext_moment = Eigen::Vector3d::Zero();

  /// Total non-gravity force along w3, m (a3 − g3): contacts (eq. 3) plus the external force.
  double axis_force() const { return mass * (a3 - gravity.z()); }
  /// Contact force sum along w3 imposed by eq. (3): m a3 − m g3 − f_e3.
  double prescribed_contact_force() const { return axis_force() - ext_force.z(); }
  /// ∫ r3 over the sample.
  double axis_integral() const {
    const double T = duration;
    return T * r3 + 0.5 * T * T * v3 + T * T * T / 6.0 * a3;
  }
};

/// Fills A_k (6x6) and C_k (6) of eqs. (12), (14), C_k extended with the known external wrench
/// of Section II-C.
void flywheel_state_matrices(const SampleKnowns& s, Matrix6d& A, Vector6d& C);
/// The 6 columns of B_k acting on the local wrench (f̃, l̃) of `contact`; `frame` has rows w1..w3.
void flywheel_contact_block(const SampleKnowns& s, const ContactModel& contact,
                            const Eigen::Matrix3d& frame,
                            Eigen::Ref<Eigen::Matrix<double, 6, 6>> B_block);

}  // namespace corniche::preview
