// Name lookups and the neutral configuration of a Model.
#include "control/model/model.hpp"

#include <cmath>

namespace corniche::model {

int Model::bodyId(const std::string& n) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == n) return static_cast<int>(i);
  return -1;
}

int Model::frameId(const std::string& n) const {
  for (size_t i = 0; i < frames.size(); ++i)
    if (frames[i].name == n) return static_cast<int>(i);
  return -1;
}

int Model::jointId(const std::string& n) const {
  for (size_t i = 0; i < joint_names.size(); ++i)
    if (joint_names[i] == n) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd Model::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  q(6) = 1.0;
  for (int j = 0; j < nj; ++j) {
    const double lo = q_lower(j), hi = q_upper(j);
    if (lo > 0.0 || hi < 0.0) q(7 + j) = 0.5 * (lo + hi);
  }
  return q;
}

}  // namespace corniche::model
