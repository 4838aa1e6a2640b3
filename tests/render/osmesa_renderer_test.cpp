#include "render/osmesa_renderer.h"

#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "golden_test_util.h"
#include "render/golden.h"
#include "run/golden_scenes.h"

namespace gso::render {
namespace {

using run::goldenBarrelScene;
using run::goldenSphereScene;
namespace fs = std::filesystem;

struct AaCase {
  const char* name;
  int msaa, supersample;
};

class Readback : public ::testing::TestWithParam<AaCase> {};

// Exact: cleared pixels pass through resolve and readback unchanged, so every value is checked for equality.
// An odd width (37 px = 111 bytes a row) catches a wrong GL_PACK_ALIGNMENT, the non-square odd size a
// transposition, the coloured quadrants a swapped channel order and the marker pixel at image (1, 0) a
// missing or doubled vertical flip.
TEST_P(Readback, QuadrantsChannelOrderAndVerticalFlipAreExact) {
  RenderParams p;
  p.width = 37;
  p.height = 23;
  p.msaa = GetParam().msaa;
  p.supersample = GetParam().supersample;
  OsmesaRenderer r(p);
  Image img;
  r.renderTestPattern(img);
  ASSERT_EQ(img.width, 37);
  ASSERT_EQ(img.height, 23);
  for (int y = 0; y < 23; ++y) {
    for (int x = 0; x < 37; ++x) {
      const int q = (y < 23 / 2 ? 0 : 2) + (x < 37 / 2 ? 0 : 1);
      const bool marker = x == 1 && y == 0;
      const unsigned char* want = marker ? OsmesaRenderer::kMarkerColor : OsmesaRenderer::kQuadrantColors[q];
      const uint8_t* got = img.pixel(x, y);
      ASSERT_EQ(got[0], want[0]) << "R at (" << x << ", " << y << ")";
      ASSERT_EQ(got[1], want[1]) << "G at (" << x << ", " << y << ")";
      ASSERT_EQ(got[2], want[2]) << "B at (" << x << ", " << y << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AntiAliasing, Readback,
                         ::testing::Values(AaCase{"msaa4", 4, 1}, AaCase{"none", 0, 1}, AaCase{"ss2", 0, 2}),
                         [](const auto& info) { return std::string(info.param.name); });

// Golden tolerances: llvmpipe is bit-exact run to run and across thread counts (docs/model.md §11),
// so on the recorded Mesa (tests/golden/MESA_VERSION.txt) these images match exactly. A channel tolerance of
// 3 absorbs rounding differences a different LLVM code generator may make in pow/exp; 99.5 % matching pixels
// allows ~380 of the 76,800 pixels (MSAA silhouette samples, shadow-map edge taps) to move further. A change
// of a shader constant, the light or the camera shifts tens of thousands of pixels, far above that.
constexpr int kGlTolerance = 3;
constexpr double kGlFraction = 0.995;

TEST(OsmesaRenderer, SphereMatchesGolden) {
  OsmesaRenderer r(goldenRenderParams());
  Image img;
  r.render(run::goldenSphereScene(), goldenTrail(), img);
  testing::expectMatchesGolden(img, "sphere.png", kGlTolerance, kGlFraction);
}

TEST(OsmesaRenderer, BarrelMatchesGolden) {
  OsmesaRenderer r(goldenRenderParams());
  Image img;
  r.render(run::goldenBarrelScene(), {}, img);
  testing::expectMatchesGolden(img, "barrel.png", kGlTolerance, kGlFraction);
}

TEST(OsmesaRenderer, IsDeterministicAndShadowsAndTrailShowUp) {
  RenderParams p = goldenRenderParams();
  OsmesaRenderer r(p);
  Image a, b;
  r.render(run::goldenSphereScene(), goldenTrail(), a);
  r.render(run::goldenSphereScene(), goldenTrail(), b);
  EXPECT_EQ(a.rgb, b.rgb);
  r.render(run::goldenSphereScene(), {}, b);
  EXPECT_LT(compareImages(a, b, 0).fraction_ok, 0.999) << "the trail changed nothing";
  p.shadows = false;
  OsmesaRenderer no_shadows(p);
  no_shadows.render(run::goldenSphereScene(), goldenTrail(), b);
  const ImageCompare c = compareImages(a, b, 8);
  EXPECT_LT(c.fraction_ok, 0.99) << "shadows changed nothing";
  EXPECT_GT(c.fraction_ok, 0.5) << "shadows changed too much";
}

// A frame depends on its scene only, not on the frames drawn before it: the shadow maps are cleared and
// drawn through a scissor around the texels the frame samples, so texels left from earlier frames (the robot
// elsewhere in the light's box) must never be read.
TEST(OsmesaRenderer, AFrameDoesNotDependOnTheFramesBefore) {
  const SceneDescription scene = run::goldenSphereScene();
  OsmesaRenderer fresh(goldenRenderParams()), used(goldenRenderParams());
  Image expected, img;
  fresh.render(scene, goldenTrail(), expected);
  for (int k = 0; k < 12; ++k) {
    SceneDescription moved = scene;
    const double dx = 0.35 * std::cos(0.9 * k) * (k % 4), dy = 0.35 * std::sin(1.3 * k) * (k % 3);
    for (Primitive& prim : moved.primitives) {
      prim.pose.p[0] += dx;
      prim.pose.p[1] += dy;
      prim.a[0] += dx;
      prim.a[1] += dy;
      prim.b[0] += dx;
      prim.b[1] += dy;
    }
    used.render(moved, {}, img);  // the focus, and so the light's box, stays: the shadows move in the maps
  }
  used.render(scene, goldenTrail(), img);
  const ImageCompare c = compareImages(expected, img, 0);
  EXPECT_EQ(c.max_diff, 0) << "the frame after others differs from the same frame drawn first";
}

TEST(OsmesaRenderer, MassesShowThroughTheShell) {
  // Rendering the same scene without its masses must change the pixels where the masses are seen through
  // the translucent shell.
  RenderParams p = goldenRenderParams();
  p.shadows = false;
  OsmesaRenderer r(p);
  SceneDescription with = run::goldenSphereScene(), without = with;
  without.primitives.clear();
  for (const auto& prim : with.primitives) {
    if (prim.role != "mass") without.primitives.push_back(prim);
  }
  Image a, b;
  r.render(with, {}, a);
  r.render(without, {}, b);
  // Each mass covers about 100 pixels at 320 x 240; at least 150 of the 76,800 must change clearly.
  const ImageCompare c = compareImages(a, b, 20);
  EXPECT_LT(c.fraction_ok, 1.0 - 150.0 / (320 * 240));
}

TEST(OsmesaRenderer, DescribesTheGlImplementation) {
  OsmesaRenderer r(goldenRenderParams());
  EXPECT_NE(r.description().find("Core Profile"), std::string::npos) << r.description();
}

// Shader overrides: copy shaders/ to a temp dir, break one file, point GSO_SHADER_DIR at it.
class BrokenShader : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest runs tests as parallel processes.
    dir_ =
        fs::path(GSO_BINARY_DIR) / "broken-shaders" / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const auto& e : fs::directory_iterator(fs::path(GSO_SOURCE_DIR) / "shaders")) {
      fs::copy_file(e.path(), dir_ / e.path().filename());
    }
    setenv("GSO_SHADER_DIR", dir_.c_str(), 1);
  }
  void TearDown() override { unsetenv("GSO_SHADER_DIR"); }
  void replaceIn(const std::string& file, const std::string& from, const std::string& to) {
    std::ifstream in(dir_ / file);
    std::stringstream s;
    s << in.rdbuf();
    std::string text = s.str();
    const size_t pos = text.find(from);
    ASSERT_NE(pos, std::string::npos);
    text.replace(pos, from.size(), to);
    std::ofstream(dir_ / file) << text;
  }
  // A GL failure must come as GlError (main prints it as an error, not as an internal one).
  std::string errorOfConstruction() {
    RenderParams p;
    p.width = 32;
    p.height = 32;
    try {
      OsmesaRenderer r(p);
    } catch (const GlError& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not a GlError: ") + e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(BrokenShader, UnusedRequiredUniformIsNamed) {
  replaceIn("trail.frag.glsl", "u_color.a * v_age * v_age", "v_age");
  replaceIn("trail.frag.glsl", "vec4(u_color.rgb,", "vec4(vec3(1.0),");
  const std::string e = errorOfConstruction();
  EXPECT_NE(e.find("program 'trail'"), std::string::npos) << e;
  EXPECT_NE(e.find("uniform 'u_color'"), std::string::npos) << e;
}

TEST_F(BrokenShader, CompileErrorNamesFileAndCarriesLog) {
  replaceIn("sky.frag.glsl", "float t =", "floot t =");
  const std::string e = errorOfConstruction();
  const std::string file = (dir_ / "sky.frag.glsl").string();
  EXPECT_NE(e.find("GLSL compile error in " + file + " (program 'sky', fragment stage):\n"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax error"), std::string::npos) << "the compiler log should be included: " << e;
}

TEST_F(BrokenShader, MissingFileIsAUserErrorNamingThePath) {
  fs::remove(dir_ / "shadow.vert.glsl");
  RenderParams p;
  p.width = 32;
  p.height = 32;
  try {
    OsmesaRenderer r(p);
    FAIL() << "constructed without shadow.vert.glsl";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot read shader '" + (dir_ / "shadow.vert.glsl").string() + "' (GSO_SHADER_DIR is set)");
  }
}

// The context is created before the programs are built; a program that fails, first or last, must not leak it,
// and must leave no context current that would confuse the next renderer.
TEST_F(BrokenShader, FailedConstructionFreesTheContextAndTheNextRendererWorks) {
  const int before = OsmesaRenderer::liveContexts();
  replaceIn("scene.vert.glsl", "void main", "void mian");
  EXPECT_NE(errorOfConstruction().find("GLSL link error in program 'scene'"), std::string::npos);
  EXPECT_EQ(OsmesaRenderer::liveContexts(), before);
  replaceIn("scene.vert.glsl", "void mian", "void main");
  replaceIn("trail.vert.glsl", "gl_Position", "gl_Positio");
  EXPECT_NE(errorOfConstruction().find("GLSL compile error in " + (dir_ / "trail.vert.glsl").string()),
            std::string::npos);
  EXPECT_EQ(OsmesaRenderer::liveContexts(), before);

  unsetenv("GSO_SHADER_DIR");
  {
    RenderParams p;
    p.width = 16;
    p.height = 16;
    OsmesaRenderer r(p);
    EXPECT_EQ(OsmesaRenderer::liveContexts(), before + 1);
    Image img;
    r.renderTestPattern(img);
    const uint8_t* px = img.pixel(15, 15);  // bottom right quadrant
    EXPECT_EQ(px[0], OsmesaRenderer::kQuadrantColors[3][0]);
    EXPECT_EQ(px[1], OsmesaRenderer::kQuadrantColors[3][1]);
    EXPECT_EQ(px[2], OsmesaRenderer::kQuadrantColors[3][2]);
  }
  EXPECT_EQ(OsmesaRenderer::liveContexts(), before);
}

// GSO_SHADER_DIR is where the renderer reads its shaders: the unmodified copy builds, and with one of the copy's
// files gone the construction fails naming that file in the copy.
TEST_F(BrokenShader, OverrideIsUsed) {
  EXPECT_EQ(errorOfConstruction(), "");
  fs::remove(dir_ / "sky.frag.glsl");
  const std::string error = errorOfConstruction();
  EXPECT_NE(error.find("sky.frag.glsl"), std::string::npos) << error;
  EXPECT_NE(error.find(dir_.filename().string()), std::string::npos) << error;
}

}  // namespace
}  // namespace gso::render
