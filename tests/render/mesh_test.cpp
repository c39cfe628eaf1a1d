// Meshes, cameras and overlays without a GL context: the geometry the
// renderer is given is right before any pixel is drawn.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/render/camera.hpp"
#include "engine/render/draw_list.hpp"
#include "engine/render/mesh.hpp"

namespace falconry::engine {
namespace {

constexpr double kPi = std::numbers::pi;

// every triangle's winding agrees with its vertices' normals (faces point out)
void expect_outward(const Mesh& m, const char* what) {
  int disagree = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Vec3f a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t + 1]].position,
                c = m.vertices[m.indices[t + 2]].position;
    const Vec3f face = (b - a).cross(c - a);
    if (face.norm() < 1e-9f) continue;  // a pole's degenerate triangle
    const Vec3f n = m.vertices[m.indices[t]].normal + m.vertices[m.indices[t + 1]].normal +
                    m.vertices[m.indices[t + 2]].normal;
    disagree += face.dot(n) <= 0.0f;
  }
  EXPECT_EQ(disagree, 0) << what;
  for (const MeshVertex& v : m.vertices) ASSERT_NEAR(v.normal.norm(), 1.0f, 1e-5f) << what;
}

TEST(Mesh, ClosedShapesEncloseTheirVolume) {
  EXPECT_NEAR(enclosed_volume(box_mesh()), 1.0, 1e-6);
  EXPECT_NEAR(enclosed_volume(sphere_mesh(64, 32)), 4.0 / 3.0 * kPi, 0.02 * 4.0 / 3.0 * kPi);
  EXPECT_NEAR(enclosed_volume(cylinder_mesh(64)), kPi, 0.01 * kPi);
  EXPECT_NEAR(enclosed_volume(cone_mesh(64)), kPi / 3.0, 0.01 * kPi / 3.0);
  const double r = 0.02, l = 0.1;
  EXPECT_NEAR(enclosed_volume(capsule_mesh(static_cast<float>(r), static_cast<float>(l), 64, 16)),
              kPi * r * r * l + 4.0 / 3.0 * kPi * r * r * r, 0.02 * kPi * r * r * l);
}

TEST(Mesh, FacesPointOut) {
  expect_outward(box_mesh(), "box");
  expect_outward(sphere_mesh(), "sphere");
  expect_outward(cylinder_mesh(), "cylinder");
  expect_outward(cone_mesh(), "cone");
  expect_outward(plane_mesh(), "plane");
  expect_outward(capsule_mesh(0.02f, 0.1f), "capsule");
  expect_outward(grid_mesh(flat_grid(5, 4, 1.0f, 2.0f)), "grid");
}

TEST(Mesh, AGridsNormalsFollowItsHeights) {
  HeightGrid g = flat_grid(11, 11, 1.0f, 1.0f);
  // a ramp rising along x with slope 0.5
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) g.heights[static_cast<std::size_t>(j * g.nx + i)] = 0.05f * static_cast<float>(i);
  const Mesh m = grid_mesh(g);
  ASSERT_EQ(m.vertices.size(), 121u);
  ASSERT_EQ(m.indices.size(), 10u * 10u * 6u);
  const Vec3f expected = Vec3f(-0.5f, 0.0f, 1.0f).normalized();
  for (const MeshVertex& v : m.vertices) EXPECT_LT((v.normal - expected).norm(), 1e-5f);
  EXPECT_FLOAT_EQ(m.vertices[10].position.z(), 0.5f);
  EXPECT_FLOAT_EQ(m.vertices[10].position.x(), 0.5f);
}

TEST(Camera, TheTargetProjectsToTheImageCentre) {
  OrbitCamera c;
  c.target = Vec3f(0.1f, -0.2f, 0.3f);
  c.orbit(0.7f, 0.2f);
  const Mat4f vp = perspective(0.8f, 4.0f / 3.0f, 0.01f, 10.0f) * c.view();
  const auto px = project_to_pixel(vp, c.target, 640, 480);
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 320.0f, 1e-3f);
  EXPECT_NEAR(px->y(), 240.0f, 1e-3f);
  EXPECT_NEAR((c.eye() - c.target).norm(), c.distance_m, 1e-5f);
  // up in the world is up in the image
  const auto above = project_to_pixel(vp, c.target + Vec3f(0, 0, 0.05f), 640, 480);
  ASSERT_TRUE(above);
  EXPECT_LT(above->y(), 240.0f);
  // behind the camera is nowhere
  EXPECT_FALSE(project_to_pixel(vp, c.eye() + (c.eye() - c.target), 640, 480));
}

TEST(Camera, OrbitPitchStopsShortOfThePoles) {
  OrbitCamera c;
  c.orbit(0.0f, 10.0f);
  EXPECT_LT(c.pitch_rad, 1.56f);
  const Mat4f v = c.view();
  EXPECT_TRUE(v.allFinite());
  c.zoom(1e-6f);
  EXPECT_GE(c.distance_m, 0.02f);
}

TEST(Camera, WalkingMovesAlongTheFloorWhereverYouLook) {
  WalkCamera w;
  w.position = Vec3f(0, 0, 1.6f);
  w.yaw_rad = 0.5f * static_cast<float>(kPi);  // facing +y
  w.look(0.0f, -0.4f);                          // looking down a little
  w.walk(1.0f, 0.0f, 0.0f);
  EXPECT_NEAR(w.position.y(), 1.0f, 1e-5f);
  EXPECT_NEAR(w.position.z(), 1.6f, 1e-5f) << "walking does not sink";
  w.walk(0.0f, 1.0f, 0.0f);  // to the right of +y is +x
  EXPECT_NEAR(w.position.x(), 1.0f, 1e-5f);
  // what is straight ahead projects to the centre
  const Mat4f vp = perspective(0.8f, 1.0f, 0.01f, 10.0f) * w.view();
  const auto px = project_to_pixel(vp, w.position + 2.0f * w.forward(), 100, 100);
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 50.0f, 1e-3f);
  EXPECT_NEAR(px->y(), 50.0f, 1e-3f);
}

TEST(DrawList, AnArrowSpansItsVectorAndATorqueArcTurnsTheRightHandWay) {
  DrawList d;
  const Vec3f from(0.1f, 0.2f, 0.3f), v(0.0f, 0.0f, 0.2f);
  d.arrow(from, v, Colour(1, 0, 0, 1), 0.004f);
  ASSERT_EQ(d.items.size(), 2u);
  // the cone's apex (z = 1 of the unit cone) is the arrow's tip
  const Eigen::Vector4f tip = d.items[1].model * Eigen::Vector4f(0, 0, 1, 1);
  EXPECT_LT((tip.head<3>() - (from + v)).norm(), 1e-5f);
  d.items.clear();
  d.arrow(from, Vec3f(1e-6f, 0, 0), Colour(1, 0, 0, 1), 0.004f);
  EXPECT_TRUE(d.items.empty()) << "no arrow for no force";

  // a torque about +z: the arc's head travels counter-clockwise seen from above
  d.torque_arrow(Vec3f::Zero(), Vec3f(0, 0, 0.1f), 0.4f, 0.05f, Colour(0, 1, 0, 1));
  ASSERT_GT(d.items.size(), 4u);
  const Vec3f start = d.items.front().model.block<3, 1>(0, 3);
  const Vec3f second = d.items[1].model.block<3, 1>(0, 3);
  EXPECT_GT(start.cross(second).z(), 0.0f);
  for (const DrawItem& item : d.items) EXPECT_TRUE(item.model.allFinite());
  // a device at rest's few micro-newton metres draw nothing; a hundredth of full scale does
  d.items.clear();
  d.torque_arrow(Vec3f::Zero(), Vec3f(0, 5e-6f, 0), 0.15f, 0.1f, Colour(0, 1, 0, 1));
  EXPECT_TRUE(d.items.empty());
  d.torque_arrow(Vec3f::Zero(), Vec3f(0, 0.0016f, 0), 0.15f, 0.1f, Colour(0, 1, 0, 1));
  EXPECT_FALSE(d.items.empty());
}

}  // namespace
}  // namespace falconry::engine
