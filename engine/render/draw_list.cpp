#include "engine/render/draw_list.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/rotation.hpp"

namespace falconry::engine {

Mat4f pose_matrix(const Vec3f& position, const Eigen::Quaternionf& rotation, const Vec3f& scale) {
  Mat4f m = Mat4f::Identity();
  m.block<3, 3>(0, 0) = rotation.toRotationMatrix() * scale.asDiagonal();
  m.block<3, 1>(0, 3) = position;
  return m;
}

void DrawList::add(MeshId mesh, const Mat4f& model, const Colour& colour, bool casts_shadow) {
  items.push_back(DrawItem{mesh, model, colour, casts_shadow});
}

void DrawList::add_surface(const Mesh& mesh, const Mat4f& model, const Colour& colour, bool casts_shadow) {
  add(kSurfaceMeshBase + static_cast<MeshId>(surfaces.size()), model, colour, casts_shadow);
  surfaces.push_back(&mesh);
}

void DrawList::rod(const Vec3f& from, const Vec3f& to, float radius, const Colour& colour, bool casts_shadow) {
  const float length = (to - from).norm();
  if (length < 1e-5f) return;
  add(Primitive::kCylinder,
      pose_matrix(0.5f * (from + to), rotation_between<float>(Vec3f::UnitZ(), to - from),
                  Vec3f(radius, radius, length)),
      colour, casts_shadow);
}

void DrawList::arrow(const Vec3f& from, const Vec3f& vector, const Colour& colour, float r) {
  const float length = vector.norm();
  if (length < 1e-4f) return;
  const Vec3f u = vector / length;
  const Eigen::Quaternionf q = rotation_between<float>(Vec3f::UnitZ(), u);
  const float head = std::min(0.4f * length, 6.0f * r);
  const float shaft = length - head;
  if (shaft > 0.0f) rod(from, from + shaft * u, r, colour);
  add(Primitive::kCone, pose_matrix(from + shaft * u, q, Vec3f(2.2f * r, 2.2f * r, head)), colour);
}

void DrawList::torque_arrow(const Vec3f& centre, const Vec3f& torque, float full_scale, float arc_radius_m,
                            const Colour& colour) {
  const float magnitude = torque.norm();
  // under a hundredth of full scale (an arc of 3.6 degrees) it is a device at
  // rest's noise, not a torque to show
  if (full_scale <= 0.0f || magnitude < kTorqueArrowShownFraction * full_scale) return;
  const Vec3f axis = torque / magnitude;
  const float sweep = 2.0f * std::numbers::pi_v<float> * std::min(1.0f, magnitude / full_scale);
  // two directions spanning the plane of the arc
  const Vec3f e1 = axis.unitOrthogonal();
  const Vec3f e2 = axis.cross(e1);
  const float r = 0.06f * arc_radius_m;  // tube radius
  const int segments = std::max(3, static_cast<int>(std::ceil(sweep / 0.2f)));
  auto at = [&](float a) { return centre + arc_radius_m * (std::cos(a) * e1 + std::sin(a) * e2); };
  const float head_angle = std::min(0.5f * sweep, 6.0f * r / arc_radius_m);
  const float body = sweep - head_angle;
  for (int i = 0; i < segments; ++i) {
    const float a0 = body * static_cast<float>(i) / static_cast<float>(segments);
    const float a1 = body * static_cast<float>(i + 1) / static_cast<float>(segments);
    // each piece 5 % longer than its chord, so the arc has no gaps
    const Vec3f p0 = at(a0), p1 = at(a1), overlap = 0.025f * (p1 - p0);
    rod(p0 - overlap, p1 + overlap, r, colour);
  }
  // the head, tangent to the circle where the body ends
  const Vec3f tangent = (-std::sin(body) * e1 + std::cos(body) * e2).normalized();
  const Eigen::Quaternionf q = rotation_between<float>(Vec3f::UnitZ(), tangent);
  add(Primitive::kCone, pose_matrix(at(body), q, Vec3f(2.2f * r, 2.2f * r, head_angle * arc_radius_m)), colour);
  arrow(centre, 1.3f * arc_radius_m * axis, colour, 0.5f * r);
}

}  // namespace falconry::engine
