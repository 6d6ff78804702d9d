// The sequential-impulse iterations of RobotContactSolver in link space (contact_solver.hpp).
//
// Bullet 3.24 keeps the robot's velocity change du (ndof + 6) and, for a row with Jacobian j
// and unit response d = M^-1 j^T, reads j . du, adds d * delta to du and (its
// DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS) to the btMultiBody's deltaV: 3 (ndof + 6)
// multiply-adds per row update, and a carry step makes ~30 iterations over ~80 rows. Every
// robot row here is j = C_b^T w for a block b of C, the stack of the contact links' Jacobians
// J_L (6 x (ndof + 6) at the link origin: linear, then angular velocity) and of the limit
// joints' selectors e_dof, so j . du = w . (C_b du). The iterations keep s = C du (k numbers,
// k = 6 per contact link + 1 per limit joint) and a row update adds (C d) delta =
// (G_(:, b) w) delta to s, G = C M^-1 C^T: k multiply-adds. Everything else (the rigid bodies'
// solver bodies, the order of rows and of their two sides, the projections, the friction
// limits from the normal impulses, the implicit friction cone, the residual returned) is
// Bullet's btMultiBodyConstraintSolver::solveSingleIteration, so the impulses are Bullet's up
// to rounding (link_space_test). The finish adds the iterations' total velocity change
// M^-1 C^T p = L^-1 Z p (p: the impulse changes per block entry) to deltaV in one pass, where
// Bullet added it row update by row update, and to m_data's du. Row updates that change nothing
// (a zero impulse change) are skipped, and the two rows of a friction pair update s in one pass
// (the same additions in the same order on every entry).
#include <BulletDynamics/ConstraintSolver/btSolverBody.h>

#include <algorithm>
#include <cmath>

#include "server/sim/contact_solver.hpp"

namespace corniche::sim {

int RobotContactSolver::block_of_link(int link) {
  if (block_stamp_[link + 1] == stamp_) return block_of_link_[link + 1];
  block_stamp_[link + 1] = stamp_;
  Block b;
  b.link = link;
  b.offset = k_;
  k_ += 6;
  blocks_.push_back(b);
  block_of_link_[link + 1] = static_cast<int>(blocks_.size()) - 1;
  return block_of_link_[link + 1];
}

int RobotContactSolver::block_of_dof(int dof, int link) {
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    if (blocks_[i].dof == dof) return static_cast<int>(i);
  Block b;
  b.dof = dof;
  b.joint_link = link;
  b.offset = k_;
  k_ += 1;
  blocks_.push_back(b);
  return static_cast<int>(blocks_.size()) - 1;
}

bool RobotContactSolver::add_row_side(const btMultiBodySolverConstraint& c, const SideRecord* lean,
                                      RowSide& side) {
  const bool a = c.m_multiBodyA == robot_ && c.m_multiBodyB == nullptr;
  const bool b = c.m_multiBodyB == robot_ && c.m_multiBodyA == nullptr;
  if (!a && !b) return false;  // another multibody, or the robot on both sides
  side.on_a = a;
  // the other side's solver body when it can move (the fixed body's velocity stays zero:
  // btSolverBody::internalApplyImpulse skips a body without m_originalBody)
  side.other = a ? c.m_solverBodyIdB : c.m_solverBodyIdA;
  if (side.other >= 0 && m_tmpSolverBodyPool[side.other].m_originalBody == nullptr) side.other = -1;
  const int jac = a ? c.m_jacAindex : c.m_jacBindex;
  side.jac = jac;
  const int n = robot_->getNumDofs() + 6;
  if (c.m_orgConstraint != nullptr) {
    // a joint-limit row: J = +-e_dof on the link's joint
    if (c.m_orgConstraint != limits_ || !a || c.m_linkA < 0) return false;
    const int dof = 6 + robot_->getLink(c.m_linkA).m_dofOffset;
    const btScalar direction = m_data.m_jacobians[jac + dof];
    if (direction != 1 && direction != -1) return false;
    const Block& blk = blocks_[static_cast<std::size_t>(block_of_dof(dof, c.m_linkA))];
    side.offset = blk.offset;
    side.size = 1;
    side.w[0] = direction;
    return true;
  }
  const std::size_t slot = static_cast<std::size_t>(jac / n);
  if (lean == nullptr && (slot >= records_.size() || records_[slot].link == -2)) return false;
  const SideRecord& r = lean != nullptr ? *lean : records_[slot];
  const Block& blk = blocks_[static_cast<std::size_t>(block_of_link(r.link))];
  side.offset = blk.offset;
  side.size = 6;
  std::copy(r.w, r.w + 6, side.w);
  return true;
}

bool RobotContactSolver::prepare_link_space(const btContactSolverInfo& info) {
  k_ = 0;
  blocks_.clear();
  if (!link_space_ || robot_ == nullptr || !ensure_inertia(*robot_)) return false;
  if (m_multiBodyTorsionalFrictionContactConstraints.size() > 0 ||
      m_multiBodySpinningFrictionContactConstraints.size() > 0)
    return false;
  const bool two = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
  btMultiBody& mb = *robot_;
  const int n = mb.getNumDofs() + 6;
  const std::size_t bodies = static_cast<std::size_t>(mb.getNumLinks()) + 1;
  if (block_stamp_.size() != bodies) {
    block_stamp_.assign(bodies, -1);
    block_of_link_.assign(bodies, -1);
  }
  btMultiBodyConstraintArray* arrays[3] = {&m_multiBodyNonContactConstraints,
                                           &m_multiBodyNormalContactConstraints,
                                           &m_multiBodyFrictionContactConstraints};
  int count = 0;
  for (int a = 0; a < 3; ++a) {
    const int rows = arrays[a]->size();
    sides_[a].resize(static_cast<std::size_t>(rows));
    const bool lean = lean_ && a > 0;  // the contact rows; limit rows are always full
    if (lean && lean_records_[a - 1].size() != static_cast<std::size_t>(rows)) return false;
    for (int i = 0; i < rows; ++i) {
      const btMultiBodySolverConstraint& c = (*arrays[a])[i];
      RowSide& side = sides_[a][static_cast<std::size_t>(i)];
      if (!add_row_side(c, lean ? &lean_records_[a - 1][static_cast<std::size_t>(i)] : nullptr,
                        side))
        return false;
      // a full row's warm start is in du and deltaV already, a lean row's is not
      side.start = lean ? 0.0 : btScalar(c.m_appliedImpulse);
      if (count == 0) du_index_ = side.on_a ? c.m_deltaVelAindex : c.m_deltaVelBindex;
      if ((side.on_a ? c.m_deltaVelAindex : c.m_deltaVelBindex) != du_index_) return false;
      ++count;
    }
  }
  // friction rows come in pairs of one point (Bullet's cone loop relies on it)
  const int friction = m_multiBodyFrictionContactConstraints.size();
  if (two && friction % 2 != 0) return false;
  const int k = k_;
  if (k == 0) return true;

  // each block's rows of C (J_L, or e_dof) and Z_b = L^-T C_b^T on its root path
  int joints = 0;
  for (const Block& b : blocks_) joints += b.link == -2 ? 1 : 0;
  dof_response_.resize(static_cast<std::size_t>(joints) * static_cast<std::size_t>(n));
  int j = 0;
  for (Block& b : blocks_) {
    if (b.link != -2) {
      const double* B = chain_block(mb, b.link);
      const std::vector<int>& path = chains_[static_cast<std::size_t>(b.link + 1)];
      b.J = B;
      b.Z = B + 6 * n;
      b.width = 6;
      b.path = path.data();
      b.path_size = static_cast<int>(path.size());
    } else {
      // the joint's dof ends a prefix of its link's path (its ancestors)
      chain_block(mb, b.joint_link);
      const std::vector<int>& path = chains_[static_cast<std::size_t>(b.joint_link + 1)];
      int m = 0;
      while (m < static_cast<int>(path.size()) && path[static_cast<std::size_t>(m)] != b.dof) ++m;
      if (m == static_cast<int>(path.size())) return false;
      double* z = &dof_response_[static_cast<std::size_t>(j++) * static_cast<std::size_t>(n)];
      std::fill(z, z + m, 0.0);
      z[m] = 1.0;
      inertia_.chain_half_solve(path.data(), m + 1, z, 1);
      b.J = nullptr;
      b.Z = z;
      b.width = 1;
      b.path = path.data();
      b.path_size = m + 1;
    }
  }

  // G = C M^-1 C^T = Z^T Z (symmetric), column-major. Two root paths share a prefix (their
  // common ancestors) and Z is zero off its path, so a block pair sums over that prefix only;
  // a link's diagonal block is the one its lean rows used (link_block).
  G_.resize(static_cast<std::size_t>(k) * static_cast<std::size_t>(k));
  const std::size_t ku = static_cast<std::size_t>(k);
  for (std::size_t x = 0; x < blocks_.size(); ++x) {
    const Block& cb = blocks_[x];
    for (std::size_t y = 0; y <= x; ++y) {
      const Block& rb = blocks_[y];
      const double* diag = x == y && cb.link != -2 ? link_block(mb, cb.link) : nullptr;
      int common = 0;
      const int limit = std::min(cb.path_size, rb.path_size);
      while (common < limit && cb.path[common] == rb.path[common]) ++common;
      for (int m = 0; m < cb.width; ++m) {
        for (int i = 0; i < rb.width; ++i) {
          double sum = 0;
          if (diag != nullptr) {
            sum = diag[i * 6 + m];
          } else {
            for (int t = 0; t < common; ++t) sum += cb.Z[t * cb.width + m] * rb.Z[t * rb.width + i];
          }
          const std::size_t row = static_cast<std::size_t>(rb.offset + i);
          const std::size_t col = static_cast<std::size_t>(cb.offset + m);
          G_[col * ku + row] = sum;
          G_[row * ku + col] = sum;
        }
      }
    }
  }

  // s = C du (du holds the warm starts applied in the setup)
  s_.assign(static_cast<std::size_t>(k), 0.0);
  const double* du = &m_data.m_deltaVelocities[du_index_];
  bool zero = true;
  for (int i = 0; i < n && zero; ++i) zero = du[i] == 0.0;
  for (const Block& b : blocks_) {
    if (zero) break;
    if (b.link == -2) {
      s_[b.offset] = du[b.dof];
      continue;
    }
    for (int i = 0; i < 6; ++i) {
      double sum = 0;
      for (int t = 0; t < b.path_size; ++t) sum += b.J[i * n + b.path[t]] * du[b.path[t]];
      s_[b.offset + i] = sum;
    }
  }

  // each row side's column C d = G_(:, block) w (and a lean row's warm start in s)
  g_.resize(static_cast<std::size_t>(count) * static_cast<std::size_t>(k));
  int at = 0;
  for (int a = 0; a < 3; ++a) {
    for (std::size_t r = 0; r < sides_[a].size(); ++r) {
      RowSide& side = sides_[a][r];
      side.g = at;
      double* g = &g_[static_cast<std::size_t>(at)];
      const double* G0 = &G_[static_cast<std::size_t>(side.offset) * static_cast<std::size_t>(k)];
      for (int i = 0; i < k; ++i) g[i] = side.w[0] * G0[i];
      for (int m = 1; m < side.size; ++m) {
        const double* Gm = G0 + static_cast<std::size_t>(m) * static_cast<std::size_t>(k);
        for (int i = 0; i < k; ++i) g[i] += side.w[m] * Gm[i];
      }
      const double warm = (*arrays[a])[static_cast<int>(r)].m_appliedImpulse - side.start;
      if (warm != 0.0 && side.start == 0.0 && lean_ && a > 0)
        for (int i = 0; i < k; ++i) s_[static_cast<std::size_t>(i)] += g[i] * warm;
      at += k;
    }
  }
  return true;
}

double RobotContactSolver::robot_velocity(const RowSide& side) const {
  const double* s = &s_[static_cast<std::size_t>(side.offset)];
  if (side.size == 1) return side.w[0] * s[0];
  return side.w[0] * s[0] + side.w[1] * s[1] + side.w[2] * s[2] + side.w[3] * s[3] +
         side.w[4] * s[4] + side.w[5] * s[5];
}

void RobotContactSolver::apply_robot(const RowSide& side, double impulse) {
  const double* __restrict g = &g_[static_cast<std::size_t>(side.g)];
  double* __restrict s = s_.data();
  const int k = k_;
  for (int i = 0; i < k; ++i) s[i] += g[i] * impulse;
}

btScalar RobotContactSolver::row_delta(const btMultiBodySolverConstraint& c, const RowSide& side,
                                       btSolverBody*& body_a, btSolverBody*& body_b) {
  btScalar delta = c.m_rhs - btScalar(c.m_appliedImpulse) * c.m_cfm;
  btScalar va = 0, vb = 0;
  body_a = body_b = nullptr;
  if (side.on_a) {
    va = robot_velocity(side);
  } else if (side.other >= 0) {
    body_a = &m_tmpSolverBodyPool[side.other];
    va += c.m_contactNormal1.dot(body_a->internalGetDeltaLinearVelocity()) +
          c.m_relpos1CrossNormal.dot(body_a->internalGetDeltaAngularVelocity());
  }
  if (!side.on_a) {
    vb = robot_velocity(side);
  } else if (side.other >= 0) {
    body_b = &m_tmpSolverBodyPool[side.other];
    vb += c.m_contactNormal2.dot(body_b->internalGetDeltaLinearVelocity()) +
          c.m_relpos2CrossNormal.dot(body_b->internalGetDeltaAngularVelocity());
  }
  delta -= va * c.m_jacDiagABInv;
  delta -= vb * c.m_jacDiagABInv;
  return delta;
}

namespace {

// Bullet's projection of the row's impulse + delta on [lo, hi]; returns the change made.
btScalar project(btMultiBodySolverConstraint& c, btScalar delta, btScalar lo, btScalar hi) {
  const btScalar sum = btScalar(c.m_appliedImpulse) + delta;
  if (sum < lo) {
    delta = lo - c.m_appliedImpulse;
    c.m_appliedImpulse = lo;
  } else if (sum > hi) {
    delta = hi - c.m_appliedImpulse;
    c.m_appliedImpulse = hi;
  } else {
    c.m_appliedImpulse = sum;
  }
  return delta;
}

}  // namespace

void RobotContactSolver::apply_row(const btMultiBodySolverConstraint& c, const RowSide& side,
                                   btScalar delta, btSolverBody* body_a, btSolverBody* body_b) {
  // a zero change adds zeros (exactly): a clamped friction pair of an unloaded point, a
  // separating point's normal row held at 0
  if (delta == 0) return;
  if (side.on_a)
    apply_robot(side, delta);
  else if (body_a != nullptr)
    body_a->internalApplyImpulse(c.m_contactNormal1 * body_a->internalGetInvMass(),
                                 c.m_angularComponentA, delta);
  if (!side.on_a)
    apply_robot(side, delta);
  else if (body_b != nullptr)
    body_b->internalApplyImpulse(c.m_contactNormal2 * body_b->internalGetInvMass(),
                                 c.m_angularComponentB, delta);
}

void RobotContactSolver::apply_robot_pair(const RowSide& a, double impulse_a, const RowSide& b,
                                          double impulse_b) {
  const double* __restrict ga = &g_[static_cast<std::size_t>(a.g)];
  const double* __restrict gb = &g_[static_cast<std::size_t>(b.g)];
  double* __restrict s = s_.data();
  const int k = k_;
  for (int i = 0; i < k; ++i) s[i] = (s[i] + ga[i] * impulse_a) + gb[i] * impulse_b;
}

void RobotContactSolver::apply_row_other(const btMultiBodySolverConstraint& c, const RowSide& side,
                                         btScalar delta, btSolverBody* body_a,
                                         btSolverBody* body_b) {
  if (!side.on_a && body_a != nullptr)
    body_a->internalApplyImpulse(c.m_contactNormal1 * body_a->internalGetInvMass(),
                                 c.m_angularComponentA, delta);
  if (side.on_a && body_b != nullptr)
    body_b->internalApplyImpulse(c.m_contactNormal2 * body_b->internalGetInvMass(),
                                 c.m_angularComponentB, delta);
}

btScalar RobotContactSolver::resolve_row(btMultiBodySolverConstraint& c, const RowSide& side) {
  btSolverBody *body_a, *body_b;
  const btScalar delta =
      project(c, row_delta(c, side, body_a, body_b), c.m_lowerLimit, c.m_upperLimit);
  apply_row(c, side, delta, body_a, body_b);
  return delta / c.m_jacDiagABInv;
}

btScalar RobotContactSolver::resolve_cone(btMultiBodySolverConstraint& ca, const RowSide& sa,
                                          btMultiBodySolverConstraint& cb, const RowSide& sb) {
  // both directions' changes before either is applied (B's first, as Bullet)
  btSolverBody *a_a, *a_b, *b_a, *b_b;
  btScalar delta_b = row_delta(cb, sb, b_a, b_b);
  btScalar delta_a = row_delta(ca, sa, a_a, a_b);
  const btScalar sum_a = btScalar(ca.m_appliedImpulse) + delta_a;
  const btScalar sum_b = btScalar(cb.m_appliedImpulse) + delta_b;
  if (sum_a * sum_a + sum_b * sum_b >= ca.m_lowerLimit * cb.m_lowerLimit) {
    // outside the friction disc: each component clipped to the disc along the same angle
    // (Bullet's sin and cos of atan2(sum_a, sum_b), as the ratios to the radius; atan2 of
    // zeros is 0)
    const btScalar radius = std::sqrt(sum_a * sum_a + sum_b * sum_b);
    const btScalar sin_angle = radius > 0 ? sum_a / radius : btScalar(0);
    const btScalar cos_angle = radius > 0 ? sum_b / radius : btScalar(1);
    const btScalar clip_a = btFabs(ca.m_lowerLimit * sin_angle);
    const btScalar clip_b = btFabs(cb.m_lowerLimit * cos_angle);
    delta_a = project(ca, delta_a, -clip_a, clip_a);
    delta_b = project(cb, delta_b, -clip_b, clip_b);
  } else {
    ca.m_appliedImpulse = sum_a;
    cb.m_appliedImpulse = sum_b;
  }
  if (delta_a != 0 && delta_b != 0) {
    // both rows' changes to s in one pass, A's then B's on each entry as two passes would
    apply_robot_pair(sa, delta_a, sb, delta_b);
    apply_row_other(ca, sa, delta_a, a_a, a_b);
    apply_row_other(cb, sb, delta_b, b_a, b_b);
  } else {
    apply_row(ca, sa, delta_a, a_a, a_b);
    apply_row(cb, sb, delta_b, b_a, b_b);
  }
  return delta_a / ca.m_jacDiagABInv + delta_b / cb.m_jacDiagABInv;
}

btScalar RobotContactSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                                  int numBodies, btPersistentManifold** manifolds,
                                                  int numManifolds, btTypedConstraint** constraints,
                                                  int numConstraints,
                                                  const btContactSolverInfo& info,
                                                  btIDebugDraw* debug) {
  if (iteration == 0) link_space_used_ = prepare_link_space(info);
  if (!link_space_used_)
    return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, numBodies,
                                                             manifolds, numManifolds, constraints,
                                                             numConstraints, info, debug);
  // the rigid bodies' rows (Bullet's own loop; the box against the terrain)
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, numBodies, manifolds, numManifolds, constraints, numConstraints, info,
      debug);
  bool any = false;
  // joint-limit rows, in alternating order
  btScalar non_contact = 0;
  const int limits = m_multiBodyNonContactConstraints.size();
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact = 0;
    for (int j = 0; j < limits; ++j) {
      const int i = iteration & 1 ? j : limits - 1 - j;
      const btScalar r =
          resolve_row(m_multiBodyNonContactConstraints[i], sides_[0][static_cast<std::size_t>(i)]);
      non_contact = btMax(non_contact, r * r);
      any = true;
    }
  }
  residual = btMax(residual, non_contact);
  // normal rows
  const bool active = iteration < info.m_numIterations;
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
    btScalar r = 0;
    if (active)
      r = resolve_row(m_multiBodyNormalContactConstraints[i],
                      sides_[1][static_cast<std::size_t>(i)]);
    residual = btMax(residual, r * r);
    any = true;
  }
  // friction rows, limited by their point's normal impulse
  const int friction = m_multiBodyFrictionContactConstraints.size();
  const bool cone = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) &&
                    !(info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION);
  if (active && cone) {
    for (int i = 0; i + 1 < friction; i += 2) {
      btMultiBodySolverConstraint& a = m_multiBodyFrictionContactConstraints[i];
      btMultiBodySolverConstraint& b = m_multiBodyFrictionContactConstraints[i + 1];
      if (a.m_frictionIndex != b.m_frictionIndex) continue;
      const btScalar normal =
          m_multiBodyNormalContactConstraints[a.m_frictionIndex].m_appliedImpulse;
      a.m_lowerLimit = -(a.m_friction * normal);
      a.m_upperLimit = a.m_friction * normal;
      b.m_lowerLimit = -(b.m_friction * normal);
      b.m_upperLimit = b.m_friction * normal;
      const btScalar r = resolve_cone(a, sides_[2][static_cast<std::size_t>(i)], b,
                                      sides_[2][static_cast<std::size_t>(i + 1)]);
      residual = btMax(residual, r * r);
      any = true;
    }
  } else if (active) {
    for (int i = 0; i < friction; ++i) {
      btMultiBodySolverConstraint& f = m_multiBodyFrictionContactConstraints[i];
      const btScalar normal =
          m_multiBodyNormalContactConstraints[f.m_frictionIndex].m_appliedImpulse;
      if (!(normal > btScalar(0))) continue;
      f.m_lowerLimit = -(f.m_friction * normal);
      f.m_upperLimit = f.m_friction * normal;
      const btScalar r = resolve_row(f, sides_[2][static_cast<std::size_t>(i)]);
      residual = btMax(residual, r * r);
      any = true;
    }
  }
  if (any) robot_->setPosUpdated(false);
  return residual;
}

btScalar RobotContactSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies,
                                                           int numBodies,
                                                           const btContactSolverInfo& info) {
  if (link_space_used_ && k_ > 0) {
    // Bullet applies every row update d delta to the multibody's deltaV as it goes; the sum of
    // them is M^-1 C^T p, p the impulses per block entry (w times each row's change)
    btMultiBody& mb = *robot_;
    const int n = mb.getNumDofs() + 6;
    p_.assign(static_cast<std::size_t>(k_), 0.0);
    btMultiBodyConstraintArray* arrays[3] = {&m_multiBodyNonContactConstraints,
                                             &m_multiBodyNormalContactConstraints,
                                             &m_multiBodyFrictionContactConstraints};
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < arrays[a]->size(); ++i) {
        const RowSide& side = sides_[a][static_cast<std::size_t>(i)];
        const double change = (*arrays[a])[i].m_appliedImpulse - side.start;
        for (int m = 0; m < side.size; ++m) p_[side.offset + m] += side.w[m] * change;
      }
    // M^-1 C^T p = L^-1 (sum_b Z_b p_b), each Z_b p_b on its path
    du_.assign(static_cast<std::size_t>(n), 0.0);
    for (const Block& b : blocks_)
      for (int t = 0; t < b.path_size; ++t) {
        double sum = 0;
        for (int m = 0; m < b.width; ++m) sum += b.Z[t * b.width + m] * p_[b.offset + m];
        du_[b.path[t]] += sum;
      }
    inertia_.forward_solve(du_.data());
    mb.applyDeltaVeeMultiDof2(du_.data(), 1);
    double* du = &m_data.m_deltaVelocities[du_index_];
    for (int i = 0; i < n; ++i) du[i] += du_[i];
  }
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, numBodies, info);
}

}  // namespace corniche::sim
