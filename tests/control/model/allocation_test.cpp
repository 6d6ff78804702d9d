// The algorithms never allocate once Data is sized: every heap allocation is counted while the
// whole-body cycle and the other algorithms run.
#include "control/model/all_terms.hpp"
#include "control/model/center_of_mass.hpp"
#include "control/model/centroidal.hpp"
#include "control/model/crba.hpp"
#include "control/model/forward_dynamics.hpp"
#include "control/model/jacobian.hpp"
#include "control/model/rnea.hpp"
#include "tests/control/model/robots.hpp"
#include "tests/support/allocation_counter.hpp"

namespace corniche::model::test {
namespace {

class AllocationTest : public RobotTest {};
CORNICHE_ROBOTS(AllocationTest);

TEST_P(AllocationTest, AlgorithmsDoNotAllocate) {
  const Model& m = model();
  Data data(m);
  const Eigen::VectorXd q = randomQ(), v = randomV(), a = randomV();
  Matrix6Xd J(6, m.nv);
  std::vector<Force> fext(data.nb);
  const int f = desc_->contact("left_foot")->frame_id;
  ASSERT_TRUE(corniche::test::allocation_counting_works());
  corniche::test::CountAllocations counter;
  computeAllTerms(m, data, q, v);
  frameJacobian(m, data, f, ReferenceFrame::LocalWorldAligned, J);
  Vector6d b = frameAccelerationBias(m, data, f, ReferenceFrame::Local);
  rnea(m, data, q, v, a);
  rnea(m, data, q, v, a, fext);
  crba(m, data, q);
  nonLinearEffects(m, data, q, v);
  generalizedGravity(m, data, q);
  forwardDynamics(m, data, q, v, a);
  aba(m, data, q, v, a);
  jacobianCenterOfMass(m, data, q);
  centerOfMass(m, data, q, v);
  computeCentroidalMomentumTimeVariation(m, data, q, v);
  forwardKinematics(m, data, q, v, a);
  updateFramePlacements(m, data);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(b.allFinite());
}

}  // namespace
}  // namespace corniche::model::test
