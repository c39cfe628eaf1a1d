// What one frame shows, as plain data: shapes with a pose, a scale and a
// colour, and the overlays built from them (force and torque arrows). Scenes
// fill it from a snapshot on the render thread; the renderer draws it. No GL
// here, so scenes and tests build frames without a context.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "engine/render/camera.hpp"

namespace falconry::engine {

enum class Primitive : std::uint32_t { kBox, kSphere, kCylinder, kCone, kPlane, kCount };

// a mesh the renderer holds: a primitive's id is its enum value; added meshes follow
using MeshId = std::uint32_t;
inline MeshId mesh_id(Primitive p) { return static_cast<MeshId>(p); }
// ids from here on name a frame's own surfaces (DrawList::add_surface)
inline constexpr MeshId kSurfaceMeshBase = 1u << 30;

struct Mesh;

using Colour = Eigen::Vector4f;  // linear RGB and opacity, 0..1

struct DrawItem {
  MeshId mesh = 0;
  Mat4f model = Mat4f::Identity();
  Colour colour = Colour(0.8f, 0.8f, 0.8f, 1.0f);
  bool casts_shadow = true;
};

// a model matrix: translate * rotate * scale
Mat4f pose_matrix(const Vec3f& position, const Eigen::Quaternionf& rotation = Eigen::Quaternionf::Identity(),
                  const Vec3f& scale = Vec3f::Ones());

struct DrawList {
  std::vector<DrawItem> items;
  // the region that casts and receives shadows (sets the light's frustum)
  Vec3f bounds_centre = Vec3f::Zero();
  float bounds_radius_m = 1.0f;
  // toward the light (a directional light, the sun of the room)
  Vec3f light_direction = Vec3f(0.35f, 0.25f, 1.0f).normalized();
  Colour background = Colour(0.16f, 0.17f, 0.20f, 1.0f);

  void add(MeshId mesh, const Mat4f& model, const Colour& colour, bool casts_shadow = true);
  void add(Primitive p, const Mat4f& model, const Colour& colour, bool casts_shadow = true) {
    add(mesh_id(p), model, colour, casts_shadow);
  }
  // A mesh of the scene's whose vertices change from frame to frame (a
  // tissue surface that dimples). The mesh must live until the frame is
  // drawn; the renderer keeps a buffer per surface slot (the n-th surface of
  // a frame) and replaces its vertices each frame.
  void add_surface(const Mesh& mesh, const Mat4f& model, const Colour& colour, bool casts_shadow = true);
  std::vector<const Mesh*> surfaces;
  // a cylinder of `radius` from `from` to `to`; nothing when they are closer than 10 um
  void rod(const Vec3f& from, const Vec3f& to, float radius, const Colour& colour, bool casts_shadow = true);
  // a straight arrow from `from` along `vector`; nothing when it is shorter than 0.1 mm
  void arrow(const Vec3f& from, const Vec3f& vector, const Colour& colour, float shaft_radius_m);
  // a torque: an arc of `arc_radius_m` about the axis, turning the right-hand
  // way with an arrowhead, sweeping more of the circle the larger the torque
  // (the whole circle at `full_scale`), and the axis as a thin arrow; nothing
  // under kTorqueArrowShownFraction of full scale
  static constexpr float kTorqueArrowShownFraction = 0.01f;
  void torque_arrow(const Vec3f& centre, const Vec3f& torque, float full_scale, float arc_radius_m,
                    const Colour& colour);
};

}  // namespace falconry::engine
