#include "control/preview/flywheel.hpp"

namespace corniche::preview {

void flywheel_state_matrices(const SampleKnowns& s, Matrix6d& A, Vector6d& C) {
  const double T = s.duration, m = s.mass, Fz = s.axis_force();
  const double R3 = s.axis_integral();
  const Eigen::Vector3d G = m * s.gravity + s.ext_force;  // known force (W)
  const Eigen::Vector3d& fe = s.ext_force;
  const Eigen::Vector3d& e = s.ext_moment;
  // Exact double integrator on m r_j; L1, L2 pick up −r2 Fz and +r1 Fz integrated over the
  // sample (∫ r_j = T r_j + T²/2 ṙ_j + T³/6 r̈_j).
  A.setIdentity();
  A(0, 1) = T;
  A(2, 3) = T;
  A(4, 2) = -Fz * T / m;
  A(4, 3) = -Fz * T * T / (2 * m);
  A(5, 0) = Fz * T / m;
  A(5, 1) = Fz * T * T / (2 * m);
  const double c3 = Fz * T * T * T / (6 * m);
  C << 0.5 * T * T * G.x(), T * G.x(), 0.5 * T * T * G.y(), T * G.y(),
      T * e.x() - c3 * G.y() + R3 * fe.y(), T * e.y() + c3 * G.x() - R3 * fe.x();
}

void flywheel_contact_block(const SampleKnowns& s, const ContactModel& c,
                            const Eigen::Matrix3d& frame,
                            Eigen::Ref<Eigen::Matrix<double, 6, 6>> B) {
  const double T = s.duration, m = s.mass, Fz = s.axis_force();
  const double R3 = s.axis_integral();
  const double c3 = Fz * T * T * T / (6 * m);
  const Eigen::Matrix3d M = frame * c.rotation;  // local contact → W
  const Eigen::Vector3d p = frame * c.position;  // contact point in W
  B.setZero();
  B.block<1, 3>(0, 0) = 0.5 * T * T * M.row(0);
  B.block<1, 3>(1, 0) = T * M.row(0);
  B.block<1, 3>(2, 0) = 0.5 * T * T * M.row(1);
  B.block<1, 3>(3, 0) = T * M.row(1);
  // L1: ∫ [p2 f3 − p3 f2 + l1 − r2 Fz + r3 F2]; L2: ∫ [p3 f1 − p1 f3 + l2 + r1 Fz − r3 F1].
  B.block<1, 3>(4, 0) = T * (p.y() * M.row(2) - p.z() * M.row(1)) + (R3 - c3) * M.row(1);
  B.block<1, 3>(5, 0) = T * (p.z() * M.row(0) - p.x() * M.row(2)) + (c3 - R3) * M.row(0);
  B.block<1, 3>(4, 3) = T * M.row(0);
  B.block<1, 3>(5, 3) = T * M.row(1);
}

}  // namespace corniche::preview
