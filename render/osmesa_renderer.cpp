#include "render/osmesa_renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/error.h"
#include "render/camera.h"
#include "render/gl_program.h"
#include "render/mesh.h"

namespace gso::render {
namespace {

constexpr int kShadowMapSize = 1024;                 // [texels] over 2 * kShadowHalfExtent: about 4 mm per texel
constexpr double kShadowHalfExtent = 2.0;            // [m] the light's box around the focus: robot plus its shadow
constexpr double kLightDistance = 8.0;               // [m] light-box eye from the focus along the light direction
constexpr float kTranslucentShadow = 0.45f;          // share of the light a translucent shell blocks
constexpr float kGroundHalfSize = 80.0f;             // [m] ground square; fog is complete well inside it
constexpr float kFogStart = 14.0f, kFogEnd = 55.0f;  // [m]
constexpr float kTrailHalfWidth = 0.035f;            // [m]
constexpr float kTrailHeight = 0.004f;               // [m] above the ground, clear of depth fighting
constexpr float kHorizon[3] = {0.80f, 0.84f, 0.88f};
constexpr float kZenith[3] = {0.33f, 0.52f, 0.78f};
constexpr float kTrailColor[4] = {0.95f, 0.45f, 0.10f, 0.85f};

// Towards the light, about 45 degrees high from the default chase camera's front left, so shadows fall
// behind the robot to the viewer's right and stay in view next to it.
Eigen::Vector3d lightDirection() { return Eigen::Vector3d(-0.35, -0.6, 0.72).normalized(); }

// The rectangle of ground (x0, y0, x1, y1) [m] the scene's shadow can fall on: the bounding box of each
// primitive's bounding sphere projected along the light onto z = 0 (an ellipse whose x and y half extents
// are the radius times the norms of the projection's rows), widened by the filter's reach, and clipped to
// the light's box. Outside it every shadow tap would return "lit": the plain ground shader draws there, and
// the picture is the same while the shadowed shader covers a tenth of the screen instead of a third.
std::array<double, 4> shadowCell(const SceneDescription& scene, const Eigen::Vector3d& light,
                                 const Eigen::Vector3d& focus) {
  constexpr double kFilterReach = 8.0 * 2.0 * kShadowHalfExtent / kShadowMapSize;  // [m] PCF taps and bias
  const double sx = std::sqrt(1.0 + std::pow(light.x() / light.z(), 2));
  const double sy = std::sqrt(1.0 + std::pow(light.y() / light.z(), 2));
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const Primitive& prim : scene.primitives) {
    const Eigen::Vector4d b = boundingSphere(prim);
    const double cx = b.x() - b.z() * light.x() / light.z(), cy = b.y() - b.z() * light.y() / light.z();
    x0 = std::min(x0, cx - b.w() * sx - kFilterReach);
    x1 = std::max(x1, cx + b.w() * sx + kFilterReach);
    y0 = std::min(y0, cy - b.w() * sy - kFilterReach);
    y1 = std::max(y1, cy + b.w() * sy + kFilterReach);
  }
  const double lx0 = focus.x() - kShadowHalfExtent, lx1 = focus.x() + kShadowHalfExtent;
  const double ly0 = focus.y() - kShadowHalfExtent, ly1 = focus.y() + kShadowHalfExtent;
  x0 = std::clamp(x0, lx0, lx1);
  x1 = std::clamp(x1, lx0, lx1);
  y0 = std::clamp(y0, ly0, ly1);
  y1 = std::clamp(y1, ly0, ly1);
  if (!(x1 > x0 && y1 > y0)) return {focus.x(), focus.y(), focus.x(), focus.y()};  // no shadow in the box
  return {x0, y0, x1, y1};
}

// The texels (x0, y0, x1, y1) of the shadow maps that a ground cell (x0, y0, x1, y1) [m] at z = 0 maps to
// under the light's view-projection, widened by the filter's reach and clipped to the maps.
std::array<int, 4> shadowMapTexels(const std::array<double, 4>& cell, const Eigen::Matrix4d& light_vp) {
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector4d q = light_vp * Eigen::Vector4d(cell[(c & 1) ? 2 : 0], cell[(c & 2) ? 3 : 1], 0.0, 1.0);
    const double u = (0.5 * q.x() / q.w() + 0.5) * kShadowMapSize, v = (0.5 * q.y() / q.w() + 0.5) * kShadowMapSize;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  constexpr int kTexelMargin = 4;  // the PCF taps reach 2.25 texels from the looked-up point
  return {std::clamp(static_cast<int>(std::floor(u0)) - kTexelMargin, 0, kShadowMapSize),
          std::clamp(static_cast<int>(std::floor(v0)) - kTexelMargin, 0, kShadowMapSize),
          std::clamp(static_cast<int>(std::ceil(u1)) + kTexelMargin, 0, kShadowMapSize),
          std::clamp(static_cast<int>(std::ceil(v1)) + kTexelMargin, 0, kShadowMapSize)};
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;
};

GpuMesh upload(const Mesh& m) {
  GpuMesh g;
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glGenBuffers(1, &g.ebo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, m.vertices.size() * sizeof(float), m.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, m.indices.size() * sizeof(uint32_t), m.indices.data(), GL_STATIC_DRAW);
  const GLsizei stride = Mesh::kFloatsPerVertex * sizeof(float);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  g.count = static_cast<GLsizei>(m.indices.size());
  return g;
}

void destroy(GpuMesh& g) {
  glDeleteBuffers(1, &g.vbo);
  glDeleteBuffers(1, &g.ebo);
  glDeleteVertexArrays(1, &g.vao);
}

void checkFramebuffer(const std::string& what) {
  checkGlError("OSMesa renderer: creating the " + what + " framebuffer");
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("OSMesa renderer: the " + what + " framebuffer is incomplete: glCheckFramebufferStatus gave " +
                  glCodeName(status));
  }
}

std::atomic<int> live_contexts{0};

// Owns the OSMesa context. Impl declares it first, so it is destroyed last, after the GL objects, and also
// when Impl's constructor throws half way (a shader that does not build, too many MSAA samples).
struct Context {
  OSMesaContext ctx = nullptr;
  Context() {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx == nullptr) ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (ctx == nullptr) {
      throw GlError(
          "OSMesa renderer: cannot create an OSMesa context (OSMesaCreateContextAttribs for GL 3.3 core and "
          "OSMesaCreateContextExt both returned null)");
    }
    ++live_contexts;
  }
  ~Context() {
    OSMesaDestroyContext(ctx);
    --live_contexts;
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
};

Eigen::Matrix4f toFloat(const Eigen::Matrix4d& m) { return m.cast<float>(); }

bool isTranslucent(const Primitive& p) { return p.rgba[3] < 0.999f; }

}  // namespace

struct OsmesaRenderer::Impl {
  Context context;
  OSMesaContext ctx = context.ctx;
  RenderParams params;
  // OSMesa needs a colour buffer to make the context current; all drawing goes to our own framebuffers,
  // so a tiny one does.
  std::vector<unsigned char> context_buffer = std::vector<unsigned char>(16 * 16 * 4);
  std::string description;

  std::unique_ptr<GlProgram> scene, ground, ground_plain, sky, shadow, trail;
  GpuMesh sphere, cylinder;
  GLuint empty_vao = 0, trail_vao = 0, trail_vbo = 0;

  int draw_w = 0, draw_h = 0;
  GLuint draw_fbo = 0, draw_color = 0, draw_depth = 0;
  GLuint resolve_fbo = 0, resolve_color = 0;              // equals draw_* when no resolve is needed
  GLuint shadow_fbo[2] = {0, 0}, shadow_tex[2] = {0, 0};  // 0: opaque casters, 1: translucent casters

  std::vector<uint8_t> readback;
  std::vector<float> trail_vertices;

  explicit Impl(const RenderParams& p);
  ~Impl();
  void makeCurrent();
  void createTargets();
  void drawMesh(const GpuMesh& m) {
    glBindVertexArray(m.vao);
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
  }
  const GpuMesh& meshFor(const Primitive& p) const { return p.shape == Primitive::Shape::Sphere ? sphere : cylinder; }
  void shadowPass(const std::vector<const Primitive*>& casters, int map, const Eigen::Matrix4f& light_vp);
  void drawTrail(const TrailPoints& points, const Eigen::Matrix4f& vp);
  void resolveAndRead(Image& out);
};

OsmesaRenderer::Impl::Impl(const RenderParams& p) : params(p) {
  makeCurrent();
  const char* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  description = std::string(renderer ? renderer : "?") + " | " + (version ? version : "?");
  GLint major = 0, minor = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33) throw GlError("OSMesa renderer: needs OpenGL 3.3 core, got " + description);
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (params.msaa > max_samples) {
    throw UserError("render: msaa = " + std::to_string(params.msaa) +
                    " exceeds GL_MAX_SAMPLES = " + std::to_string(max_samples) + " of " + description);
  }

  // Shadows on or off is fixed per renderer, so only that variant of the lit programs is compiled.
  std::vector<std::string> lit = {"u_light_dir", "u_eye", "u_fog_color", "u_fog_range", "u_view_proj"};
  if (params.shadows) {
    lit.insert(lit.end(), {"u_shadow_opaque", "u_shadow_translucent", "u_translucent_strength", "u_light_view_proj"});
  }
  const std::string defines = params.shadows ? "#define GSO_SHADOWS 1\n" : "";
  std::vector<std::string> scene_uniforms = lit;
  scene_uniforms.insert(scene_uniforms.end(),
                        {"u_model", "u_normal_matrix", "u_color", "u_pattern", "u_rim", "u_shininess"});
  std::vector<std::string> ground_uniforms = lit;
  ground_uniforms.insert(ground_uniforms.end(), {"u_rect"});
  scene = std::make_unique<GlProgram>("scene", scene_uniforms, defines);
  ground = std::make_unique<GlProgram>("ground", ground_uniforms, defines);
  if (params.shadows) {
    ground_plain = std::make_unique<GlProgram>(
        "ground",
        std::vector<std::string>{"u_light_dir", "u_eye", "u_fog_color", "u_fog_range", "u_view_proj", "u_rect"});
  }
  sky = std::make_unique<GlProgram>(
      "sky", std::vector<std::string>{"u_inv_view_proj", "u_eye", "u_horizon_color", "u_zenith_color"});
  shadow = std::make_unique<GlProgram>("shadow", std::vector<std::string>{"u_model", "u_light_view_proj"});
  trail = std::make_unique<GlProgram>("trail", std::vector<std::string>{"u_view_proj", "u_color"});

  // 48 x 24 keeps the shell's silhouette round at 720p; the cylinder's 48 sides likewise.
  sphere = upload(makeUvSphere(24, 48));
  cylinder = upload(makeCylinder(48));
  glGenVertexArrays(1, &empty_vao);
  glGenVertexArrays(1, &trail_vao);
  glGenBuffers(1, &trail_vbo);
  glBindVertexArray(trail_vao);
  glBindBuffer(GL_ARRAY_BUFFER, trail_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 4 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  checkGlError("OSMesa renderer: uploading the meshes and trail buffer");
  createTargets();
}

void OsmesaRenderer::Impl::createTargets() {
  draw_w = params.width * params.supersample;
  draw_h = params.height * params.supersample;
  const bool multisample = params.msaa > 0;
  glGenFramebuffers(1, &draw_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo);
  // One renderbuffer per attachment, multisampled when MSAA is on.
  auto attach = [&](GLuint& buffer, GLenum format, GLenum attachment) {
    glGenRenderbuffers(1, &buffer);
    glBindRenderbuffer(GL_RENDERBUFFER, buffer);
    if (multisample) {
      glRenderbufferStorageMultisample(GL_RENDERBUFFER, params.msaa, format, draw_w, draw_h);
    } else {
      glRenderbufferStorage(GL_RENDERBUFFER, format, draw_w, draw_h);
    }
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffer);
  };
  attach(draw_color, GL_RGBA8, GL_COLOR_ATTACHMENT0);
  attach(draw_depth, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
  checkFramebuffer("draw (" + std::to_string(draw_w) + "x" + std::to_string(draw_h) + ", " +
                   std::to_string(params.msaa) + " MSAA samples)");

  if (multisample || params.supersample > 1) {
    glGenFramebuffers(1, &resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glGenRenderbuffers(1, &resolve_color);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, params.width, params.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    checkFramebuffer("resolve (" + std::to_string(params.width) + "x" + std::to_string(params.height) + ")");
  } else {
    resolve_fbo = draw_fbo;
    resolve_color = draw_color;
  }

  for (int i = 0; i < 2; ++i) {
    glGenTextures(1, &shadow_tex[i]);
    glBindTexture(GL_TEXTURE_2D, shadow_tex[i]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0, GL_DEPTH_COMPONENT,
                 GL_UNSIGNED_INT, nullptr);
    // Linear filtering of a compare texture returns the bilinearly weighted pass fraction of 4 texels:
    // each PCF tap is already a small soft step.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_fbo[i]);
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo[i]);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex[i], 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    checkFramebuffer("shadow map (" + std::to_string(kShadowMapSize) + "^2)");
    // Until the first shadow pass a map reads as "lit everywhere".
    glClear(GL_DEPTH_BUFFER_BIT);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  readback.resize(static_cast<size_t>(params.width) * params.height * 4);
}

OsmesaRenderer::Impl::~Impl() {
  // The GL objects go with the context in any case; deleting them needs it current, or another renderer's
  // objects with the same names would go instead.
  if (OSMesaGetCurrentContext() != ctx && !OSMesaMakeCurrent(ctx, context_buffer.data(), GL_UNSIGNED_BYTE, 16, 16)) {
    for (auto* program : {&scene, &ground, &ground_plain, &sky, &shadow, &trail}) {
      if (*program) (*program)->abandon();
    }
    return;
  }
  destroy(sphere);
  destroy(cylinder);
  glDeleteVertexArrays(1, &empty_vao);
  glDeleteVertexArrays(1, &trail_vao);
  glDeleteBuffers(1, &trail_vbo);
  if (resolve_fbo != draw_fbo) {
    glDeleteFramebuffers(1, &resolve_fbo);
    glDeleteRenderbuffers(1, &resolve_color);
  }
  glDeleteFramebuffers(1, &draw_fbo);
  glDeleteRenderbuffers(1, &draw_color);
  glDeleteRenderbuffers(1, &draw_depth);
  glDeleteFramebuffers(2, shadow_fbo);
  glDeleteTextures(2, shadow_tex);
  scene.reset();
  ground.reset();
  ground_plain.reset();
  sky.reset();
  shadow.reset();
  trail.reset();
}

void OsmesaRenderer::Impl::makeCurrent() {
  // Several renderers may live on one thread (tests, golden update), so each call re-binds its own context.
  if (OSMesaGetCurrentContext() == ctx) return;
  if (!OSMesaMakeCurrent(ctx, context_buffer.data(), GL_UNSIGNED_BYTE, 16, 16)) {
    throw GlError("OSMesa renderer: OSMesaMakeCurrent failed for its 16x16 RGBA buffer");
  }
}

void OsmesaRenderer::Impl::shadowPass(const std::vector<const Primitive*>& casters, int map,
                                      const Eigen::Matrix4f& light_vp) {
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo[map]);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glClear(GL_DEPTH_BUFFER_BIT);
  if (casters.empty()) return;
  shadow->use();
  shadow->setMat4("u_light_view_proj", light_vp.data());
  for (const Primitive* p : casters) {
    const Eigen::Matrix4f model = toFloat(modelMatrix(*p));
    shadow->setMat4("u_model", model.data());
    drawMesh(meshFor(*p));
  }
}

void OsmesaRenderer::Impl::drawTrail(const TrailPoints& points, const Eigen::Matrix4f& vp) {
  trail_vertices.clear();
  const size_t n = points.size();
  Eigen::Vector2f last_dir(1, 0);
  for (size_t i = 0; i < n; ++i) {
    const size_t i0 = i == 0 ? 0 : i - 1, i1 = std::min(i + 1, n - 1);
    Eigen::Vector2f d(static_cast<float>(points[i1][0] - points[i0][0]),
                      static_cast<float>(points[i1][1] - points[i0][1]));
    // Standing still gives no direction; keep the previous one so the ribbon does not collapse or twist.
    if (d.norm() > 1e-6f) last_dir = d.normalized();
    const Eigen::Vector2f side(-last_dir.y() * kTrailHalfWidth, last_dir.x() * kTrailHalfWidth);
    const float age = n > 1 ? static_cast<float>(i) / static_cast<float>(n - 1) : 1.0f;
    const float x = static_cast<float>(points[i][0]), y = static_cast<float>(points[i][1]);
    trail_vertices.insert(trail_vertices.end(), {x + side.x(), y + side.y(), kTrailHeight, age});
    trail_vertices.insert(trail_vertices.end(), {x - side.x(), y - side.y(), kTrailHeight, age});
  }
  glBindBuffer(GL_ARRAY_BUFFER, trail_vbo);
  glBufferData(GL_ARRAY_BUFFER, trail_vertices.size() * sizeof(float), trail_vertices.data(), GL_STREAM_DRAW);
  trail->use();
  trail->setMat4("u_view_proj", vp.data());
  trail->set("u_color", kTrailColor[0], kTrailColor[1], kTrailColor[2], kTrailColor[3]);
  glBindVertexArray(trail_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, static_cast<GLsizei>(2 * n));
}

void OsmesaRenderer::Impl::resolveAndRead(Image& out) {
  if (resolve_fbo != draw_fbo) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo);
    // A 2:1 linear blit samples exactly between four source pixels: a 2x2 box filter.
    glBlitFramebuffer(0, 0, draw_w, draw_h, 0, 0, params.width, params.height, GL_COLOR_BUFFER_BIT,
                      params.supersample > 1 ? GL_LINEAR : GL_NEAREST);
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  // RGBA matches the render target, so Mesa copies rows straight out; asking for GL_RGB makes llvmpipe run a
  // format-converting blit that cost ~50 ms a frame at 720p. Alpha is dropped and the rows flipped below.
  glReadPixels(0, 0, params.width, params.height, GL_RGBA, GL_UNSIGNED_BYTE, readback.data());
  checkGlError("OSMesa renderer: drawing and reading back a " + std::to_string(params.width) + "x" +
               std::to_string(params.height) + " frame");
  // GL's first row is the bottom one; Image's is the top one. OpenCV's SIMD conversion drops alpha a row at
  // a time (a third of the time of a plain loop at 720p).
  out.resize(params.width, params.height);
  const size_t w = static_cast<size_t>(params.width);
  for (int y = 0; y < params.height; ++y) {
    const cv::Mat src(1, params.width, CV_8UC4, readback.data() + 4 * w * (params.height - 1 - y));
    cv::Mat dst(1, params.width, CV_8UC3, out.rgb.data() + 3 * w * y);
    cv::cvtColor(src, dst, cv::COLOR_RGBA2RGB);
  }
}

OsmesaRenderer::OsmesaRenderer(const RenderParams& params) {
  validate(params);
  impl_ = std::make_unique<Impl>(params);
}

OsmesaRenderer::~OsmesaRenderer() = default;

int OsmesaRenderer::liveContexts() { return live_contexts.load(); }

std::string OsmesaRenderer::description() const { return impl_->description; }
const RenderParams& OsmesaRenderer::params() const { return impl_->params; }

void OsmesaRenderer::render(const SceneDescription& scene, const TrailPoints& trail_points, Image& out) {
  Impl& r = *impl_;
  const RenderParams& p = r.params;
  r.makeCurrent();
  const CameraView cam = cameraFor(p.camera, scene, static_cast<double>(p.width) / p.height);
  const Eigen::Matrix4f vp = toFloat(cam.viewProjection());
  const Eigen::Matrix4f inv_vp = toFloat(cam.viewProjection().inverse());
  const Eigen::Vector3f eye = cam.eye.cast<float>();

  // Opaque robot parts first, then ground, then sky on the far plane: llvmpipe tests depth before shading, so
  // pixels hidden by what is already drawn cost (almost) nothing.
  // Light box centred on the focus, moved in whole texels so shadow edges do not crawl as the robot rolls.
  const Eigen::Vector3d light = lightDirection();
  const Eigen::Vector3d focus(scene.focus[0], scene.focus[1], 0.0);
  const Eigen::Matrix4d light_view = lookAt(focus + kLightDistance * light, focus, Eigen::Vector3d::UnitZ());
  Eigen::Matrix4d light_proj = orthographic(-kShadowHalfExtent, kShadowHalfExtent, -kShadowHalfExtent,
                                            kShadowHalfExtent, 0.5, 2.0 * kLightDistance);
  const Eigen::Vector4d origin = light_proj * light_view * Eigen::Vector4d(0, 0, 0, 1);
  const double half_map = 0.5 * kShadowMapSize;
  light_proj(0, 3) += (std::round(origin.x() * half_map) - origin.x() * half_map) / half_map;
  light_proj(1, 3) += (std::round(origin.y() * half_map) - origin.y() * half_map) / half_map;
  const Eigen::Matrix4f light_vp = toFloat(light_proj * light_view);

  std::vector<const Primitive*> opaque, translucent;
  for (const Primitive& prim : scene.primitives) (isTranslucent(prim) ? translucent : opaque).push_back(&prim);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);
  glDepthMask(GL_TRUE);
  // The ground the robot's shadow can reach: the only ground that takes shadow taps.
  const std::array<double, 4> cell = p.shadows ? shadowCell(scene, light, focus) : std::array<double, 4>{};
  if (p.shadows) {
    // Only the maps' texels under the cell are ever sampled: the light is orthographic along its direction,
    // so the robot's parts map to the same texels as their shadows on the cell. Clearing and drawing the maps
    // through a scissor around those texels (plus the filter's reach) gives the same depths there and skips
    // the rest of the 1024^2 texels (render-only with shadows at 720p: 38 -> 45 fps).
    const std::array<int, 4> texels = shadowMapTexels(cell, light_proj * light_view);
    glEnable(GL_SCISSOR_TEST);
    glScissor(texels[0], texels[1], texels[2] - texels[0], texels[3] - texels[1]);
    // Slope-scaled offset against acne on the curved casters; the shaders add a constant bias.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 4.0f);
    r.shadowPass(opaque, 0, light_vp);
    r.shadowPass(translucent, 1, light_vp);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_SCISSOR_TEST);
  }

  glBindFramebuffer(GL_FRAMEBUFFER, r.draw_fbo);
  glViewport(0, 0, r.draw_w, r.draw_h);
  glClear(GL_DEPTH_BUFFER_BIT);

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.shadow_tex[0]);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, r.shadow_tex[1]);
  const Eigen::Vector3f l = light.cast<float>();
  auto setLit = [&](const GlProgram& prog, bool shadowed = true) {
    prog.use();
    if (p.shadows && shadowed) {
      prog.set("u_shadow_opaque", 0);
      prog.set("u_shadow_translucent", 1);
      prog.set("u_translucent_strength", kTranslucentShadow);
      prog.setMat4("u_light_view_proj", light_vp.data());
    }
    prog.set("u_light_dir", l.x(), l.y(), l.z());
    prog.set("u_eye", eye.x(), eye.y(), eye.z());
    prog.set("u_fog_color", kHorizon[0], kHorizon[1], kHorizon[2]);
    prog.set("u_fog_range", kFogStart, kFogEnd);
    prog.setMat4("u_view_proj", vp.data());
  };

  setLit(*r.scene);
  auto drawPrimitive = [&](const Primitive& prim, int pattern, float rim) {
    const Eigen::Matrix4d model = modelMatrix(prim);
    const Eigen::Matrix4f model_f = toFloat(model);
    const Eigen::Matrix3f normal = model.topLeftCorner<3, 3>().inverse().transpose().cast<float>();
    r.scene->setMat4("u_model", model_f.data());
    r.scene->setMat3("u_normal_matrix", normal.data());
    r.scene->set("u_color", prim.rgba[0], prim.rgba[1], prim.rgba[2], prim.rgba[3]);
    r.scene->set("u_pattern", pattern);
    r.scene->set("u_rim", rim);
    r.drawMesh(r.meshFor(prim));
  };
  r.scene->set("u_shininess", 48.0f);
  for (const Primitive* prim : opaque) drawPrimitive(*prim, 0, 0.0f);

  // Ground as a 3 x 3 grid: only the centre cell, where the robot's shadow can fall, takes shadow taps.
  const float fx = static_cast<float>(focus.x()), fy = static_cast<float>(focus.y());
  float xs[4] = {fx - kGroundHalfSize, fx - kGroundHalfSize, fx + kGroundHalfSize, fx + kGroundHalfSize};
  float ys[4] = {fy - kGroundHalfSize, fy - kGroundHalfSize, fy + kGroundHalfSize, fy + kGroundHalfSize};
  if (p.shadows) {
    xs[1] = static_cast<float>(cell[0]);
    ys[1] = static_cast<float>(cell[1]);
    xs[2] = static_cast<float>(cell[2]);
    ys[2] = static_cast<float>(cell[3]);
  }
  glBindVertexArray(r.empty_vao);
  setLit(*r.ground);
  r.ground->set("u_rect", xs[1], ys[1], xs[2], ys[2]);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  if (p.shadows) {
    setLit(*r.ground_plain, false);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == 1 && j == 1) continue;
        r.ground_plain->set("u_rect", xs[i], ys[j], xs[i + 1], ys[j + 1]);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      }
    }
  }

  r.sky->use();
  r.sky->setMat4("u_inv_view_proj", inv_vp.data());
  r.sky->set("u_eye", eye.x(), eye.y(), eye.z());
  r.sky->set("u_horizon_color", kHorizon[0], kHorizon[1], kHorizon[2]);
  r.sky->set("u_zenith_color", kZenith[0], kZenith[1], kZenith[2]);
  glDepthMask(GL_FALSE);
  glBindVertexArray(r.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);

  if (p.trail && trail_points.size() >= 2) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    r.drawTrail(trail_points, vp);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  if (!translucent.empty()) {
    // Far to near, each shell inside-out first (back faces, then front faces), without depth writes, so the
    // opaque masses drawn above show through both layers.
    std::sort(translucent.begin(), translucent.end(), [&](const Primitive* a, const Primitive* b) {
      const auto dist = [&](const Primitive* q) {
        const Eigen::Vector3d c = modelMatrix(*q).block<3, 1>(0, 3);
        return (c - cam.eye).squaredNorm();
      };
      return dist(a) > dist(b);
    });
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    glEnable(GL_CULL_FACE);
    setLit(*r.scene);
    if (p.shadows) r.scene->set("u_translucent_strength", 0.0f);
    r.scene->set("u_shininess", 96.0f);
    for (const Primitive* prim : translucent) {
      int pattern = 0;
      if (prim->role == "shell") pattern = prim->shape == Primitive::Shape::Sphere ? 1 : 2;
      glCullFace(GL_FRONT);
      drawPrimitive(*prim, pattern, 0.45f);
      glCullFace(GL_BACK);
      drawPrimitive(*prim, pattern, 0.45f);
    }
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }
  glBindVertexArray(0);
  r.resolveAndRead(out);
}

void OsmesaRenderer::renderTestPattern(Image& out) {
  Impl& r = *impl_;
  r.makeCurrent();
  const int s = r.params.supersample, w = r.params.width, h = r.params.height;
  glBindFramebuffer(GL_FRAMEBUFFER, r.draw_fbo);
  glViewport(0, 0, r.draw_w, r.draw_h);
  glEnable(GL_SCISSOR_TEST);
  // Image rows [0, h/2) are GL rows [h - h/2, h).
  const int left_w = w / 2, top_h = h / 2;
  const int rects[4][4] = {{0, h - top_h, left_w, top_h},
                           {left_w, h - top_h, w - left_w, top_h},
                           {0, 0, left_w, h - top_h},
                           {left_w, 0, w - left_w, h - top_h}};
  auto clearRect = [&](const int* rect, const unsigned char* rgb) {
    glScissor(rect[0] * s, rect[1] * s, rect[2] * s, rect[3] * s);
    glClearColor(rgb[0] / 255.0f, rgb[1] / 255.0f, rgb[2] / 255.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  };
  for (int q = 0; q < 4; ++q) clearRect(rects[q], kQuadrantColors[q]);
  const int marker[4] = {1, h - 1, 1, 1};
  clearRect(marker, kMarkerColor);
  glDisable(GL_SCISSOR_TEST);
  r.resolveAndRead(out);
}

}  // namespace gso::render
