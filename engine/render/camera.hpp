// Cameras for a z-up world: one that orbits a point (inspecting a device or a
// plate), one that walks (the seed's room is meant to be walked through).
// Both give OpenGL view matrices; projection is a separate perspective.
#pragma once

#include <optional>

#include <Eigen/Geometry>

namespace falconry::engine {

using Mat4f = Eigen::Matrix4f;
using Vec3f = Eigen::Vector3f;

Mat4f look_at(const Vec3f& eye, const Vec3f& target, const Vec3f& up = Vec3f::UnitZ());
Mat4f perspective(float fovy_rad, float aspect, float near_m, float far_m);
Mat4f orthographic(float left, float right, float bottom, float top, float near_m, float far_m);

// The pixel (x right, y down, from the top-left corner) where `p` lands, or
// nothing when it is behind the camera.
std::optional<Eigen::Vector2f> project_to_pixel(const Mat4f& view_projection, const Vec3f& p, int width, int height);

class OrbitCamera {
 public:
  Vec3f target = Vec3f::Zero();
  float distance_m = 0.6f;
  float yaw_rad = 0.0f;    // about z; 0 looks from +x toward the target
  float pitch_rad = 0.4f;  // above the horizon

  // where a scene's camera starts
  void home(const Vec3f& at, float distance, float yaw, float pitch) {
    target = at;
    distance_m = distance;
    yaw_rad = yaw;
    pitch_rad = pitch;
  }
  void orbit(float dyaw_rad, float dpitch_rad);
  void zoom(float factor);  // distance *= factor, within 2 cm .. 50 m
  // moves the target in the view plane by a fraction of the distance
  void pan(float right, float up);
  Vec3f eye() const;
  Mat4f view() const { return look_at(eye(), target); }
};

class WalkCamera {
 public:
  Vec3f position = Vec3f(2.0f, 0.0f, 1.6f);  // eye height of a standing person
  float yaw_rad = 3.14159265f;                  // facing -x
  float pitch_rad = 0.0f;

  void look(float dyaw_rad, float dpitch_rad);
  // metres along the horizontal facing direction, to the right, and up
  void walk(float forward_m, float right_m, float up_m);
  Vec3f forward() const;
  Mat4f view() const { return look_at(position, position + forward()); }
};

}  // namespace falconry::engine
