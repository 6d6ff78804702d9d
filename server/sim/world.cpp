// World: owns the Bullet world and runs the step pipeline
//   actuation (PD or torque, saturated) -> Bullet step -> sensing (state, contacts, objects).
#include "server/sim/world.hpp"

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <stdexcept>

#include "server/sim/bullet_robot.hpp"
#include "server/sim/contact_sensing.hpp"
#include "server/sim/contact_solver.hpp"
#include "server/sim/environment.hpp"
#include "server/sim/near_phase.hpp"

namespace corniche::sim {
namespace {

// Contact friction is the smaller of the two materials' (Bullet's default is their product).
btScalar min_friction(const btCollisionObject* a, const btCollisionObject* b) {
  return std::min(a->getFriction(), b->getFriction());
}

Eigen::Isometry3d iso(const model::SE3& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = X.R;
  out.translation() = X.p;
  return out;
}

// The usual group/mask test, then the robot's own table of excluded self-collision pairs.
struct SelfCollisionFilter : btOverlapFilterCallback {
  const BulletRobot* robot = nullptr;
  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    const bool groups = (p0->m_collisionFilterGroup & p1->m_collisionFilterMask) != 0 &&
                        (p1->m_collisionFilterGroup & p0->m_collisionFilterMask) != 0;
    if (!groups || robot == nullptr) return groups;
    const int a = robot->body_of(static_cast<const btCollisionObject*>(p0->m_clientObject));
    const int b = robot->body_of(static_cast<const btCollisionObject*>(p1->m_clientObject));
    return a < 0 || b < 0 || robot->may_collide(a, b);
  }
};

// Bullet's multibody world, optionally without predictMultiBodyTransforms: before the
// collision step it integrates a copy of every multibody's positions and writes the link
// colliders' interpolation transforms, which only the continuous collision detection of rigid
// bodies reads (btCollisionWorld::updateSingleAabb, btDiscreteDynamicsWorld's CCD sweeps); the
// rigid bodies' own prediction still runs.
class DynamicsWorld final : public btMultiBodyDynamicsWorld {
 public:
  DynamicsWorld(btDispatcher* d, btBroadphaseInterface* b, btMultiBodyConstraintSolver* s,
                btCollisionConfiguration* c, bool skip_link_prediction)
      : btMultiBodyDynamicsWorld(d, b, s, c), skip_(skip_link_prediction) {}
  void predictUnconstraintMotion(btScalar dt) override {
    if (skip_)
      btDiscreteDynamicsWorld::predictUnconstraintMotion(dt);
    else
      btMultiBodyDynamicsWorld::predictUnconstraintMotion(dt);
  }

 private:
  bool skip_;
};

}  // namespace

struct World::Impl {
  const model::RobotDescription& robot;
  scene::Scene scene;
  WorldOptions opt;
  Eigen::VectorXd q0;

  // Bullet, rebuilt by build()
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<ShapeStore> shapes;
  std::unique_ptr<BulletRobot> bt_robot;
  std::unique_ptr<Environment> env;
  SelfCollisionFilter self_filter;

  // commands
  JointMode mode = JointMode::PositionPd;
  Eigen::VectorXd q_ref, v_ref, tau_ff, tau_cmd, kp, kd;
  // sensing
  Eigen::VectorXd q, v, tau;
  std::vector<SurfaceContact> contacts;
  std::vector<SurfaceMount> mounts;
  std::vector<int> surface_of_body;  // (bodies) the contact surface mounted on it, -1 none
  std::vector<std::string> env_names;
  ContactScratch scratch;
  std::vector<ObjectState> objects;
  std::vector<Eigen::Isometry3d> body_poses;
  long steps = 0;
  double mass = 0.0;

  Impl(const model::RobotDescription& r, const scene::Scene& s, const WorldOptions& o)
      : robot(r), scene(s), opt(o) {
    const model::Model& m = robot.model;
    if (!(opt.dt > 0.0)) throw std::invalid_argument("WorldOptions::dt must be > 0");
    q0 = initial_configuration(robot, scene);
    q.resize(m.nq);
    v.resize(m.nv);
    tau = Eigen::VectorXd::Zero(m.nj);
    kp.resize(m.nj);
    kd.resize(m.nj);
    for (int j = 0; j < m.nj; ++j) {
      kp[j] = robot.gains[j].kp;
      kd[j] = robot.gains[j].kd;
    }
    surface_of_body.assign(m.bodies.size(), -1);
    for (const auto& c : robot.contacts) {
      const model::Frame& f = m.frames[c.frame_id];
      if (surface_of_body[f.body] < 0) surface_of_body[f.body] = static_cast<int>(mounts.size());
      mounts.push_back({f.body, iso(f.X_body_frame)});
      SurfaceContact sc;
      sc.name = c.name;
      sc.frame = c.frame_id;
      sc.touching.reserve(64);
      contacts.push_back(sc);
    }
    for (const auto& t : scene.terrain) env_names.push_back(t.name);
    for (const auto& ob : scene.objects) {
      env_names.push_back(ob.name);
      objects.push_back({ob.name, {}, {}, {}});
    }
    scratch.env_force.resize(mounts.size() * env_names.size());
    scratch.object_force.resize(mounts.size() * scene.objects.size());
    body_poses.resize(m.bodies.size());
    gCalculateCombinedFrictionCallback = &min_friction;
    build();
  }

  ~Impl() { teardown(); }

  void teardown() {
    if (!world) return;
    env->remove_from(*world);
    bt_robot->remove_from(*world);
    world.reset();
    env.reset();
    bt_robot.reset();
    solver.reset();
    broadphase.reset();
    dispatcher.reset();
    config.reset();
    shapes.reset();
  }

  void build() {
    teardown();
    const model::Model& m = robot.model;
    config = std::make_unique<btDefaultCollisionConfiguration>();
    // a full contact patch in one step for a sole on a plane or a box (not one point per
    // step accumulated in the manifold), so a foot does not rock when it lands
    config->setPlaneConvexMultipointIterations();
    config->setConvexConvexMultipointIterations();
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    if (opt.skip_far_plane_pairs) dispatcher->setNearCallback(&skip_far_plane_pairs);
    broadphase = std::make_unique<btDbvtBroadphase>();
    if (opt.shared_contact_basis)
      solver = std::make_unique<RobotContactSolver>(3, opt.link_space_iterations);
    else
      solver = std::make_unique<btMultiBodyConstraintSolver>();
    world = std::make_unique<DynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                            config.get(), opt.skip_link_prediction);
    world->setGravity(to_bt(scene.gravity));
    btContactSolverInfo& info = world->getSolverInfo();
    info.m_numIterations = opt.solver_iterations;
    info.m_erp2 = opt.contact_erp;
    info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_USE_WARMSTARTING;
    info.m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
    if (opt.warm_start > 0.0) {
      // Bullet's articulated warm start: normal and limit rows start from warm_start times
      // last step's impulse (the normal ones rescaled by the change of their right-hand side)
      info.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
      info.m_articulatedWarmstartingFactor = opt.warm_start;
    }
    // stop iterating once the impulses have converged (warm-started contacts at rest take a
    // few iterations; contact changes use up to solver_iterations)
    info.m_leastSquaresResidualThreshold = opt.solver_residual;
    // Bullet's m_deterministicOverlappingPairs sorts a copy of the pairs every step (one
    // allocation per step); the pair order is already reproducible here because the world
    // is always built in the same order and run on one thread (sim_determinism_test).
    world->getDispatchInfo().m_deterministicOverlappingPairs = false;

    shapes = std::make_unique<ShapeStore>();
    RobotBuildOptions ro;
    ro.self_collision = opt.self_collision;
    ro.joint_limits = opt.joint_limits;
    ro.limit_rows = opt.limit_rows;
    bt_robot = std::make_unique<BulletRobot>(m, *shapes, ro);
    // robot colliders carrying a contact surface get its friction (min() with the terrain's)
    for (std::size_t s = 0; s < mounts.size(); ++s)
      bt_robot->collider(mounts[s].body)->setFriction(robot.contacts[s].friction);
    if (opt.self_collision) {
      bt_robot->exclude_self_collisions(q0);
      self_filter.robot = bt_robot.get();
      world->getPairCache()->setOverlapFilterCallback(&self_filter);
    }
    bt_robot->add_to(*world);
    env = std::make_unique<Environment>(scene, *shapes);
    env->add_to(*world);

    mass = 0.0;
    const btMultiBody& mb = bt_robot->multibody();
    mass += mb.getBaseMass();
    for (int k = 0; k < mb.getNumLinks(); ++k) mass += mb.getLinkMass(k);

    bt_robot->set_state(q0, Eigen::VectorXd::Zero(m.nv));
    q_ref = q0.tail(m.nj);
    v_ref = Eigen::VectorXd::Zero(m.nj);
    tau_ff = Eigen::VectorXd::Zero(m.nj);
    tau_cmd = Eigen::VectorXd::Zero(m.nj);
    tau.setZero();
    steps = 0;
    // sense the initial state (no contact forces yet)
    bt_robot->get_state(q, v);
    sense_bodies();
    for (auto& c : contacts) {
      c.wrench.setZero();
      c.in_contact = false;
      c.points = 0;
      c.cop.setZero();
      c.touching.clear();
      c.object_wrench.setZero();
      c.object = -1;
    }
    for (auto& o : objects) {
      o.robot_wrench.setZero();
      o.environment_wrench.setZero();
    }
  }

  void sense_bodies() {
    for (std::size_t i = 0; i < body_poses.size(); ++i)
      body_poses[i] = bt_robot->body_pose(static_cast<int>(i));
    for (int k = 0; k < env->object_count(); ++k) {
      const btRigidBody& b = env->object(k);
      objects[k].pose = to_eigen(b.getWorldTransform());
      objects[k].linear_velocity = to_eigen(b.getLinearVelocity());
      objects[k].angular_velocity = to_eigen(b.getAngularVelocity());
    }
  }

  void actuate() {
    const model::Model& m = robot.model;
    btMultiBody& mb = bt_robot->multibody();
    for (int j = 0; j < m.nj; ++j) {
      const double qj = q[7 + j], vj = v[6 + j];
      double t = mode == JointMode::PositionPd
                     ? kp[j] * (q_ref[j] - qj) + kd[j] * (v_ref[j] - vj) + tau_ff[j]
                     : tau_cmd[j];
      const double limit = m.tau_max[j];
      t = std::clamp(t, -limit, limit);
      tau[j] = t;
      // passive joint damping of the URDF acts besides the actuator
      mb.addJointTorque(j, t - m.bodies[j + 1].damping * vj);
    }
  }

  void step() {
    bt_robot->update_limits(*world, 0.05);
    actuate();
    world->stepSimulation(opt.dt, 0, opt.dt);
    ++steps;
    bt_robot->get_state(q, v);
    sense_bodies();
    measure_contacts(*dispatcher, *bt_robot, mounts, env_names,
                     static_cast<int>(scene.terrain.size()), opt.dt, opt.contact_threshold, scratch,
                     contacts, objects);
  }
};

World::World(const model::RobotDescription& robot, const scene::Scene& scene,
             const WorldOptions& options)
    : impl_(std::make_unique<Impl>(robot, scene, options)) {}
World::~World() = default;

void World::reset() {
  impl_->build();
}
void World::step() {
  impl_->step();
}

void World::set_mode(JointMode mode) {
  impl_->mode = mode;
}
JointMode World::mode() const {
  return impl_->mode;
}

void World::set_position_targets(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& v_ref) {
  impl_->q_ref = q_ref;
  impl_->v_ref = v_ref;
}
void World::set_feedforward(const Eigen::VectorXd& tau_ff) {
  impl_->tau_ff = tau_ff;
}
void World::set_torques(const Eigen::VectorXd& tau) {
  impl_->tau_cmd = tau;
}
void World::set_gains(const Eigen::VectorXd& kp, const Eigen::VectorXd& kd) {
  impl_->kp = kp;
  impl_->kd = kd;
}

const Eigen::VectorXd& World::q() const {
  return impl_->q;
}
const Eigen::VectorXd& World::v() const {
  return impl_->v;
}
Eigen::Isometry3d World::base_pose() const {
  return impl_->body_poses[0];
}
const Eigen::VectorXd& World::applied_torques() const {
  return impl_->tau;
}
const std::vector<SurfaceContact>& World::contacts() const {
  return impl_->contacts;
}
const std::vector<ObjectState>& World::objects() const {
  return impl_->objects;
}
const std::vector<Eigen::Isometry3d>& World::body_poses() const {
  return impl_->body_poses;
}
double World::time() const {
  return static_cast<double>(impl_->steps) * impl_->opt.dt;
}
long World::steps() const {
  return impl_->steps;
}
void World::link_touches(std::vector<LinkTouch>& out) const {
  collect_link_touches(*impl_->dispatcher, *impl_->bt_robot, impl_->surface_of_body,
                       impl_->env_names, impl_->opt.dt, out);
}
StepStats World::last_step_stats() const {
  StepStats st;
  btCollisionDispatcher& d = *impl_->dispatcher;
  st.manifolds = d.getNumManifolds();
  for (int k = 0; k < st.manifolds; ++k)
    st.contact_points += d.getManifoldByIndexInternal(k)->getNumContacts();
  st.constraint_rows = -1;
  if (const auto* s = dynamic_cast<const RobotContactSolver*>(impl_->solver.get())) {
    st.constraint_rows = s->constraint_rows();
    st.contact_solves = s->contact_solves();
    st.link_space = s->link_space_size();
  }
  st.solver_iterations = impl_->solver->m_analyticsData.m_numIterationsUsed;
  return st;
}
const WorldOptions& World::options() const {
  return impl_->opt;
}
const model::RobotDescription& World::robot() const {
  return impl_->robot;
}
const scene::Scene& World::scene() const {
  return impl_->scene;
}
double World::robot_mass() const {
  return impl_->mass;
}
const Eigen::VectorXd& World::initial_q() const {
  return impl_->q0;
}

}  // namespace corniche::sim
