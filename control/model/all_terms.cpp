// computeAllTerms: one kinematic pass shared by every quantity of the control cycle.
#include "control/model/all_terms.hpp"

#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/crba.hpp"
#include "control/model/rnea.hpp"

namespace corniche::model {

void computeAllTerms(const Model& model, Data& data, const ConstVectorRef& q,
                     const ConstVectorRef& v) {
  forwardKinematics(model, data, q, v);
  updateFramePlacements(model, data);
  updateCrba(model, data);
  updateNonLinearEffects(model, data);
  updateCentroidal(model, data, &v);  // also fills J, com, mass
  updateCenterOfMass(model, data, true, true);
}

}  // namespace corniche::model
