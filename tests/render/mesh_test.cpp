#include "render/mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace gso::render {
namespace {

Eigen::Vector3f position(const Mesh& m, uint32_t i) {
  return {m.vertices[6 * i], m.vertices[6 * i + 1], m.vertices[6 * i + 2]};
}

// Every triangle must face outwards (counter-clockwise seen from outside), or back-face culling of the
// translucent shell would draw the wrong half first.
void expectOutwardTriangles(const Mesh& m) {
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3f a = position(m, m.indices[t]), b = position(m, m.indices[t + 1]),
                          c = position(m, m.indices[t + 2]);
    const Eigen::Vector3f n = (b - a).cross(c - a);
    ASSERT_GT(n.norm(), 1e-7f) << "degenerate triangle " << t / 3;
    EXPECT_GT(n.dot((a + b + c) / 3.0f), 0.0f) << "triangle " << t / 3 << " faces inwards";
  }
}

TEST(Mesh, UvSphereIsUnitAndOutward) {
  const Mesh m = makeUvSphere(12, 24);
  for (size_t i = 0; i < m.vertexCount(); ++i) {
    EXPECT_NEAR(position(m, static_cast<uint32_t>(i)).norm(), 1.0f, 1e-6f);  // float rounding of sin/cos
  }
  expectOutwardTriangles(m);
}

TEST(Mesh, CylinderIsClosedAndOutward) {
  const Mesh m = makeCylinder(16);
  expectOutwardTriangles(m);
  // side (2 per slice) + two caps (1 per slice each)
  EXPECT_EQ(m.indices.size() / 3, 16u * 4u);
}

}  // namespace
}  // namespace gso::render
