#include "engine/physics_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <stdexcept>

namespace falconry::engine {

namespace {
btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btTransform bt(const BodyPose& p) {
  return btTransform(btQuaternion(p.orientation.x(), p.orientation.y(), p.orientation.z(), p.orientation.w()),
                     bt(p.position_m));
}
}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btTypedConstraint>> constraints;

  int add(std::unique_ptr<btCollisionShape> shape, double mass, const BodyPose& pose, BodyKind kind,
          const Material& m) {
    const double body_mass = kind == BodyKind::dynamic ? mass : 0.0;
    btVector3 inertia(0, 0, 0);
    if (body_mass > 0) shape->calculateLocalInertia(body_mass, inertia);
    auto state = std::make_unique<btDefaultMotionState>(bt(pose));
    btRigidBody::btRigidBodyConstructionInfo info(body_mass, state.get(), shape.get(), inertia);
    info.m_friction = m.friction;
    info.m_rollingFriction = m.rolling_friction;
    info.m_restitution = m.restitution;
    auto body = std::make_unique<btRigidBody>(info);
    if (kind == BodyKind::kinematic) {
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    }
    // a haptic scene is touched at any moment: nothing may fall asleep
    body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(body.get());
    shapes.push_back(std::move(shape));
    motion_states.push_back(std::move(state));
    bodies.push_back(std::move(body));
    return static_cast<int>(bodies.size()) - 1;
  }

  btRigidBody& body(int i) const {
    if (i < 0 || i >= static_cast<int>(bodies.size())) throw std::out_of_range("no such body");
    return *bodies[static_cast<std::size_t>(i)];
  }
};

PhysicsWorld::PhysicsWorld(const Vec3& gravity) : impl_(std::make_unique<Impl>()) {
  impl_->world.setGravity(bt(gravity));
  // keep both friction impulses of every contact, so the wrench includes them
  impl_->world.getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
}

PhysicsWorld::~PhysicsWorld() {
  for (auto& c : impl_->constraints) impl_->world.removeConstraint(c.get());
  for (auto& b : impl_->bodies) impl_->world.removeRigidBody(b.get());
}

void PhysicsWorld::add_pivot(int i, const Vec3& world_point) {
  btRigidBody& b = impl_->body(i);
  const btVector3 local = b.getCenterOfMassTransform().inverse() * bt(world_point);
  auto c = std::make_unique<btPoint2PointConstraint>(b, local);
  impl_->world.addConstraint(c.get(), true);
  impl_->constraints.push_back(std::move(c));
}

void PhysicsWorld::apply_torque(int i, const Vec3& torque_Nm) { impl_->body(i).applyTorque(bt(torque_Nm)); }

int PhysicsWorld::add_box(const Vec3& half, double mass, const BodyPose& pose, BodyKind kind, const Material& m) {
  return impl_->add(std::make_unique<btBoxShape>(bt(half)), mass, pose, kind, m);
}

int PhysicsWorld::add_sphere(double radius, double mass, const BodyPose& pose, BodyKind kind, const Material& m) {
  return impl_->add(std::make_unique<btSphereShape>(radius), mass, pose, kind, m);
}

int PhysicsWorld::add_plane(const Vec3& normal, double offset, const Material& m) {
  return impl_->add(std::make_unique<btStaticPlaneShape>(bt(normal.normalized()), offset), 0.0, BodyPose{},
                    BodyKind::fixed, m);
}

void PhysicsWorld::set_kinematic_pose(int i, const BodyPose& pose) {
  btRigidBody& b = impl_->body(i);
  b.getMotionState()->setWorldTransform(bt(pose));
}

void PhysicsWorld::reset_body(int i, const BodyPose& pose) {
  btRigidBody& b = impl_->body(i);
  b.setWorldTransform(bt(pose));
  b.getMotionState()->setWorldTransform(bt(pose));
  b.setLinearVelocity(btVector3(0, 0, 0));
  b.setAngularVelocity(btVector3(0, 0, 0));
  b.clearForces();
  impl_->world.getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(b.getBroadphaseHandle(),
                                                                              impl_->world.getDispatcher());
}

void PhysicsWorld::step(double dt) {
  if (dt != last_dt_ && dt > 0.0) {
    btContactSolverInfo& info = impl_->world.getSolverInfo();
    info.m_erp = info.m_erp2 = std::min(1.0, dt / kCorrection_s);
  }
  impl_->world.stepSimulation(dt, 1, dt);
  last_dt_ = dt;
}

BodyPose PhysicsWorld::pose(int i) const {
  btTransform t;
  const btRigidBody& b = impl_->body(i);
  if (b.getMotionState()) {
    b.getMotionState()->getWorldTransform(t);
  } else {
    t = b.getWorldTransform();
  }
  const btQuaternion q = t.getRotation();
  return BodyPose{eig(t.getOrigin()), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
}

Vec3 PhysicsWorld::linear_velocity(int i) const { return eig(impl_->body(i).getLinearVelocity()); }
Vec3 PhysicsWorld::angular_velocity(int i) const { return eig(impl_->body(i).getAngularVelocity()); }

Wrench PhysicsWorld::contact_wrench(int on, int from, const Vec3& point) const {
  Wrench w;
  if (last_dt_ <= 0.0) return w;
  const btCollisionObject* a = &impl_->body(on);
  const btCollisionObject* b = &impl_->body(from);
  btDispatcher* d = impl_->world.getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = d->getManifoldByIndexInternal(m);
    double sign;
    if (manifold->getBody0() == a && manifold->getBody1() == b) {
      sign = 1.0;  // the impulses act on body 0 as stored
    } else if (manifold->getBody0() == b && manifold->getBody1() == a) {
      sign = -1.0;
    } else {
      continue;
    }
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      // normal points from body 1 to body 0; friction along the two lateral directions
      const btVector3 impulse = pt.m_normalWorldOnB * pt.getAppliedImpulse() +
                                pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
      const Vec3 f = sign * eig(impulse) / last_dt_;
      const Vec3 at = eig(sign > 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      w.force_N += f;
      w.torque_Nm += (at - point).cross(f);
    }
  }
  return w;
}

bool PhysicsWorld::in_contact(int x, int y) const {
  const btCollisionObject* a = &impl_->body(x);
  const btCollisionObject* b = &impl_->body(y);
  btDispatcher* d = impl_->world.getDispatcher();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = d->getManifoldByIndexInternal(m);
    const bool pair = (manifold->getBody0() == a && manifold->getBody1() == b) ||
                      (manifold->getBody0() == b && manifold->getBody1() == a);
    if (!pair) continue;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      if (manifold->getContactPoint(p).getDistance() < 1e-4) return true;
    }
  }
  return false;
}

}  // namespace falconry::engine
