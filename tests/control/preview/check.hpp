// Independent checks of a preview plan: the constraints (3), (9)–(11) re-evaluated from the
// plan's wrenches, and a fine Newton–Euler integration of eqs. (1)–(2) in the world frame.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/preview/plan.hpp"
#include "control/preview/schedule.hpp"

namespace corniche::preview::testing {

/// Largest violation of (3), (9)–(11) over the plan (N or N m), recomputed from the schedule's
/// contact polygons (not from the QP rows).
inline double max_constraint_violation(const Schedule& s, const PreviewPlan& p) {
  double worst = 0.0;
  for (int k = 0; k < p.num_samples; ++k) {
    double sum3 = 0.0;
    for (int j = 0; j < p.contact_count[k]; ++j) {
      const ContactModel& c = s.contacts[p.contact_ids[k * p.max_contacts + j]];
      const Vector6d& w = p.wrench(k, j);
      const double fx = w(0), fy = w(1), fz = w(2), lx = w(3), ly = w(4);
      worst = std::max(worst, -fz);                             // (9)
      worst = std::max(worst, std::abs(fx) - c.friction * fz);  // (10)
      worst = std::max(worst, std::abs(fy) - c.friction * fz);
      // (11): the CoP (−l̃y, l̃x)/f̃z lies inside the polygon (cross-product test per edge).
      for (int e = 0; e < c.num_edges; ++e)
        worst = std::max(worst, -c.cop[e].dot(Eigen::Vector3d(lx, ly, fz)));
      sum3 += s.frame.row(2).dot(c.rotation * w.head<3>());
    }
    worst = std::max(worst, std::abs(sum3 - p.prescribed_force[k]));  // (3)
  }
  return worst;
}

/// World-frame rigid-body state of the reduced model.
struct NewtonEulerState {
  Eigen::Vector3d r, v, L;
};

/// Integrates m r̈ = Σ f + f_e + m g and L̇ = Σ (p − r) × f + l (+ external) with RK4, n_sub
/// steps per sample, applying the plan's wrenches (held per sample) and the schedule's mass
/// changes and external wrenches; returns the state at every sample boundary.
inline std::vector<NewtonEulerState> integrate_newton_euler(const Schedule& s, const PreviewPlan& p,
                                                            NewtonEulerState x, double mass,
                                                            int n_sub = 200) {
  std::vector<NewtonEulerState> out{x};
  for (int k = 0; k < p.num_samples; ++k) {
    const double t0 = p.times[k], T = p.times[k + 1] - t0;
    for (const MassChange& mc : s.mass_changes) {
      if (std::abs(mc.time - t0) < 1e-6 && k > 0) {
        x.r = (mass * x.r + mc.mass * mc.position) / (mass + mc.mass);
        x.v = mass * x.v / (mass + mc.mass);
        mass += mc.mass;
      }
    }
    Eigen::Vector3d fe, le;
    s.external.empty() ? (fe.setZero(), le.setZero(), void())
                       : s.external[0].at(t0 + 0.5 * T, fe, le);
    const Eigen::Vector3d pe = s.external.empty() ? Eigen::Vector3d::Zero() : s.external[0].point;
    auto deriv = [&](const NewtonEulerState& y) {
      NewtonEulerState d;
      Eigen::Vector3d F = fe, M = (pe - y.r).cross(fe) + le;
      for (int j = 0; j < p.contact_count[k]; ++j) {
        const ContactModel& c = s.contacts[p.contact_ids[k * p.max_contacts + j]];
        const Vector6d& w = p.wrench(k, j);
        const Eigen::Vector3d f = c.rotation * w.head<3>(), l = c.rotation * w.tail<3>();
        F += f;
        M += (c.position - y.r).cross(f) + l;
      }
      d.r = y.v;
      d.v = F / mass + s.gravity;
      d.L = M;
      return d;
    };
    const double h = T / n_sub;
    for (int i = 0; i < n_sub; ++i) {
      auto add = [](const NewtonEulerState& a, const NewtonEulerState& b, double c) {
        return NewtonEulerState{a.r + c * b.r, a.v + c * b.v, a.L + c * b.L};
      };
      const NewtonEulerState k1 = deriv(x), k2 = deriv(add(x, k1, h / 2)),
                             k3 = deriv(add(x, k2, h / 2)), k4 = deriv(add(x, k3, h));
      x.r += h / 6 * (k1.r + 2 * k2.r + 2 * k3.r + k4.r);
      x.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
      x.L += h / 6 * (k1.L + 2 * k2.L + 2 * k3.L + k4.L);
    }
    out.push_back(x);
  }
  return out;
}

}  // namespace corniche::preview::testing
