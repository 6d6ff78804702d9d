// Data: every array sized once from the model.
#include "control/model/data.hpp"

namespace corniche::model {

Data::Data(const Model& model)
    : nb(static_cast<int>(model.bodies.size())),
      nv(model.nv),
      nq(model.nq),
      nf(static_cast<int>(model.frames.size())),
      X_parent_body(nb),
      X_world_body(nb),
      X_world_frame(nf),
      v_body(nb),
      a_bias_body(nb),
      a_body(nb),
      J(Matrix6Xd::Zero(6, nv)),
      f_body(nb),
      tau(Eigen::VectorXd::Zero(nv)),
      nle(Eigen::VectorXd::Zero(nv)),
      g(Eigen::VectorXd::Zero(nv)),
      Ic(nb),
      M(Eigen::MatrixXd::Zero(nv, nv)),
      ddq(Eigen::VectorXd::Zero(nv)),
      llt(nv),
      IA(nb, Matrix6d::Zero()),
      pA(nb, Vector6d::Zero()),
      U(nb, Vector6d::Zero()),
      D(nb, 0.0),
      u(nb, 0.0),
      c_body(nb),
      Jcom(Matrix3Xd::Zero(3, nv)),
      subtree_mass(nb, 0.0),
      subtree_moment(nb, Eigen::Vector3d::Zero()),
      Ic_world(nb),
      Ag(Matrix6Xd::Zero(6, nv)) {}

}  // namespace corniche::model
