// computeAllTerms: one kinematic pass shared by every quantity of the control cycle. The
// centroidal quantities come from CRBA's base rows (M[0:6, k] is the momentum, in base axes
// about the base origin, of a unit rate of dof k) instead of a second composite-inertia pass.
#include "control/model/all_terms.hpp"

#include "control/model/crba.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"

namespace corniche::model {

void computeAllTerms(const Model& model, Data& data, const ConstVectorRef& q,
                     const ConstVectorRef& v) {
  forwardKinematics(model, data, q, v);
  updateFramePlacements(model, data);
  updateJointJacobians(model, data);
  updateCrba(model, data);
  updateNonLinearEffects(model, data);

  const SE3& X0 = data.X_world_body[0];
  const Inertia& I0 = data.Ic[0];  // whole robot, base frame
  data.mass = I0.m;
  data.com = X0.act(I0.com());
  const Eigen::Vector3d r = X0.p - data.com;  // base origin seen from the CoM
  // Base-frame momenta -> world axes about the CoM: f = R f_b, n = R n_b + r x f.
  const Eigen::Matrix3d rxR = skew(r) * X0.R;
  data.Ag.topRows<3>().noalias() = X0.R * data.M.topRows<3>();
  data.Ag.bottomRows<3>().noalias() = X0.R * data.M.middleRows<3>(3);
  data.Ag.bottomRows<3>().noalias() += rxR * data.M.topRows<3>();
  data.hg.noalias() = data.Ag * v;
  // Momentum rate for a = 0: nle's base rows minus the weight (nle = h_dot - gravity wrench).
  const Motion g_base{X0.R.transpose() * model.gravity, Eigen::Vector3d::Zero()};
  const Force rate_b = Force{data.nle.head<3>(), data.nle.segment<3>(3)} + I0 * g_base;
  const Eigen::Vector3d f = X0.R * rate_b.f;
  data.dAg_v.head<3>() = f;
  data.dAg_v.tail<3>() = X0.R * rate_b.n + r.cross(f);
  data.Jcom = data.Ag.topRows<3>() / data.mass;
  data.com_vel = data.hg.head<3>() / data.mass;
  data.com_acc_bias = data.dAg_v.head<3>() / data.mass;
}

}  // namespace corniche::model
