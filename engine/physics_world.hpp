// A Bullet world (double precision) stepped at the haptic rate, with the
// contact wrench one body exerts on another about a chosen point, summed from
// the contact manifolds of the last step (normal and friction impulses over
// the step). Bullet stays behind this header.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/eigen_types.hpp"
#include "engine/safety.hpp"

namespace falconry::engine {

struct Material {
  double friction = 0.5;
  double rolling_friction = 0.0;
  double restitution = 0.0;
};

struct BodyPose {
  BodyPose() = default;
  // (no aggregate initialisation: a braced {} Eigen quaternion is left uninitialised)
  explicit BodyPose(const Vec3& p, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity())
      : position_m(p), orientation(q) {}
  Vec3 position_m = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

enum class BodyKind { dynamic, fixed, kinematic };

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const Vec3& gravity_m_s2 = Vec3(0, 0, -9.81));
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // bodies are numbered in the order they are added; mass is ignored unless dynamic
  int add_box(const Vec3& half_extents_m, double mass_kg, const BodyPose& pose, BodyKind kind,
              const Material& material = {});
  int add_sphere(double radius_m, double mass_kg, const BodyPose& pose, BodyKind kind, const Material& material = {});
  // an infinite static plane {p : n . p = offset}
  int add_plane(const Vec3& normal, double offset_m, const Material& material = {});

  // moves a kinematic body; Bullet infers its velocity from the motion
  void set_kinematic_pose(int body, const BodyPose& pose);
  // places a dynamic body, at rest
  void reset_body(int body, const BodyPose& pose);

  // a ball joint between a dynamic body and the world at `world_point`
  void add_pivot(int body, const Vec3& world_point);
  // a torque on a dynamic body over the next step (cleared after it)
  void apply_torque(int body, const Vec3& torque_Nm);

  // one step of exactly dt (no substeps: the haptic loop is the clock, and
  // every tick reads the contact of its own step). The solver's error
  // reduction (Bullet's ERP, for contacts and joints) is set from dt so that
  // a penetration or a joint's drift is taken out over kCorrection_s whatever
  // the rate: a fixed ERP per step corrects four times as fast at 4 kHz as at
  // 1 kHz. (Chosen over a fixed 1 ms internal step, which at 4 kHz would
  // hold each contact's wrench for four ticks and make the higher rate buy
  // nothing.)
  void step(double dt_s);
  // Bullet's default ERP of 0.2 at 1 kHz
  static constexpr double kCorrection_s = 5e-3;

  BodyPose pose(int body) const;
  Vec3 linear_velocity(int body) const;
  Vec3 angular_velocity(int body) const;

  // The force and torque (about `point`, world frame) that body `from` exerted
  // on body `on` during the last step. Rolling friction is not included.
  Wrench contact_wrench(int on, int from, const Vec3& point) const;
  bool in_contact(int a, int b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double last_dt_ = 0.0;
};

}  // namespace falconry::engine
