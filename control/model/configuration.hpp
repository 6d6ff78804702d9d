// Configuration-space operations on the manifold R^3 x SO(3) x R^nj.
#pragma once

#include <random>

#include "control/model/model.hpp"

namespace corniche::model {

/// q_out = q (+) v dt (nq): base pose X_world_base * exp(v_base dt) (local twist, SE(3)
/// exponential), quaternion renormalised; joints q + v dt. q_out may alias q.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out);

/// The tangent vector d (nv) with q1 = q0 (+) d (base: SE(3) logarithm of X0^-1 X1).
void difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> d);

/// A random configuration (nq): joints uniform within their limits (continuous: [-pi, pi]),
/// base position in [-1, 1]^3, uniformly random orientation.
Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& rng);

/// SE(3) exponential of a twist [v; w] (body frame).
SE3 exp6(const Vector6d& nu);
/// SE(3) logarithm, the inverse of exp6 (rotation angle < pi).
Vector6d log6(const SE3& X);

}  // namespace corniche::model
