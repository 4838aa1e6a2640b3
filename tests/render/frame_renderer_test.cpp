#include "render/renderers.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "render/golden.h"
#include "run/golden_scenes.h"

namespace gso::render {
namespace {

using run::goldenBarrelScene;
using run::goldenSphereScene;

TEST(NullRenderer, FillsBackgroundAndRecordsCalls) {
  RenderParams p;
  p.width = 64;
  p.height = 48;
  auto r = makeRenderer(p, true);
  auto* null = dynamic_cast<NullRenderer*>(r.get());
  ASSERT_NE(null, nullptr);
  Image img;
  const SceneDescription s = run::goldenSphereScene();
  r->render(s, goldenTrail(), img);
  r->render(s, {}, img);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  ASSERT_EQ(img.rgb.size(), 64u * 48u * 3u);
  for (int y : {0, 47}) {
    for (int x : {0, 63}) {
      EXPECT_EQ(img.pixel(x, y)[0], NullRenderer::kBackground[0]);
      EXPECT_EQ(img.pixel(x, y)[1], NullRenderer::kBackground[1]);
      EXPECT_EQ(img.pixel(x, y)[2], NullRenderer::kBackground[2]);
    }
  }
  EXPECT_EQ(null->calls(), 2);
  EXPECT_DOUBLE_EQ(null->lastTime(), s.time);
  EXPECT_EQ(null->lastPrimitiveCount(), s.primitives.size());
  EXPECT_EQ(null->lastTrailCount(), 0u);
  EXPECT_EQ(r->description(), "null renderer");
}

TEST(MakeRenderer, ValidatesParametersFirst) {
  RenderParams p;
  p.width = 8000;
  try {
    makeRenderer(p, true);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "render: width = 8000 is out of range [16, 7680]");
  }
}

#ifndef GSO_HAVE_OSMESA
TEST(MakeRenderer, GlRendererNeedsOsmesa) {
  try {
    makeRenderer(RenderParams{}, false);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("built without OSMesa"), std::string::npos) << e.what();
  }
}
#endif

TEST(GoldenScenes, HaveTheRobotsParts) {
  const SceneDescription s = run::goldenSphereScene();
  int shells = 0, masses = 0, axes = 0;
  for (const auto& p : s.primitives) {
    shells += p.role == "shell";
    masses += p.role == "mass";
    axes += p.role == "axis";
  }
  EXPECT_EQ(shells, 1);
  EXPECT_EQ(masses, 3);
  EXPECT_EQ(axes, 3);
  const SceneDescription b = run::goldenBarrelScene();
  EXPECT_EQ(b.primitives.back().shape, Primitive::Shape::Cylinder);
  EXPECT_DOUBLE_EQ(b.primitives.back().radius, 0.5);
  EXPECT_DOUBLE_EQ(b.primitives.back().half_length, 0.5);
}

}  // namespace
}  // namespace gso::render
