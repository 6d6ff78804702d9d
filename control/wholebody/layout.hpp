// Where each block of the whole-body QP's decision vector lives (eq. (18)):
//   x = [ q̈_robot (nv) | q̈_object (6 or 0) | λ_e→r, λ_o↔r (Σ generators) | τ (n actuated) ]
// or, with lambda_first (the reduced QP as solved: its Hessian is then an arrowhead, the
// contacts' force blocks first, the dense acceleration block last, see wholebody_qp.cpp):
//   y = [ λ (Σ generators) | q̈_robot (nv) | q̈_object (6 or 0) ]
#pragma once

#include <array>

namespace corniche::wholebody {

/// Largest number of simultaneously active contacts the QP is sized for.
inline constexpr int kMaxContacts = 8;

/// Offsets and sizes of the QP variables; the only place that knows them.
struct VariableLayout {
  int nv = 0;          ///< robot generalized velocity size (6 floating-base + joints)
  int n_object = 0;    ///< 6 while an object is held, else 0
  int n_lambda = 0;    ///< total friction-cone generator coefficients of all active contacts
  int n_tau = 0;       ///< actuated joints (nv - 6)
  int n_contacts = 0;  ///< active contacts
  std::array<int, kMaxContacts> lambda_offset{};  ///< start of contact i's λ in x
  std::array<int, kMaxContacts> lambda_size{};    ///< its number of generators

  bool lambda_first = false;  ///< λ before the accelerations (no τ: the reduced QP)

  int qdd() const { return lambda_first ? n_lambda : 0; }  ///< q̈_robot start
  int qdd_object() const { return qdd() + nv; }            ///< q̈_object start (if n_object > 0)
  int n_accel() const { return nv + n_object; }            ///< all accelerations
  int lambda() const { return lambda_first ? 0 : n_accel(); }  ///< λ start
  int tau() const { return n_accel() + n_lambda; }             ///< τ start (after both)
  int n() const { return n_accel() + n_lambda + n_tau; }       ///< total variables
};

}  // namespace corniche::wholebody
