// A linked GLSL program built from shaders/<name>.vert.glsl and shaders/<name>.frag.glsl. The uniforms a
// program needs are declared by its user and checked right after linking, so a renamed or optimised-away
// uniform is a clear error instead of a silently black frame. Internal to render/ (includes GL).
#pragma once

// GL_GLEXT_PROTOTYPES is defined for all of gso_render (libOSMesa exports every entry point; no loader).
#include <GL/gl.h>
#include <GL/glext.h>

#include <map>
#include <string>
#include <vector>

namespace gso::render {

// Text of a shader file: from $GSO_SHADER_DIR when set (for editing shaders without a rebuild), otherwise the
// copy embedded at build time. Lines `#include "file.glsl"` are replaced by that file's text. A file missing
// from $GSO_SHADER_DIR is a UserError.
std::string shaderSource(const std::string& file);
// Where a shader file is read from, for messages: "<GSO_SHADER_DIR>/<file>" or "shaders/<file>" (embedded).
std::string shaderOrigin(const std::string& file);

// "GL_INVALID_OPERATION (0x0502)"; likewise for framebuffer status codes.
std::string glCodeName(GLenum code);
// Throws GlError "<what> raised <code>" if the GL error flag is set; `what` names the calls just made.
void checkGlError(const std::string& what);

class GlProgram {
 public:
  // `defines` (e.g. "#define GSO_SHADOWS\n") goes right after each stage's #version line. Throws GlError
  // naming the shader file and carrying the compiler's log, or naming the program and its link log or the
  // missing uniform.
  GlProgram(const std::string& name, const std::vector<std::string>& required_uniforms,
            const std::string& defines = "");
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void use() const { glUseProgram(id_); }
  // Location of a declared uniform; asking for an undeclared one is a programming error (std::logic_error).
  GLint loc(const std::string& uniform) const;
  void set(const std::string& u, int v) const { glUniform1i(loc(u), v); }
  void set(const std::string& u, float v) const { glUniform1f(loc(u), v); }
  void set(const std::string& u, float x, float y) const { glUniform2f(loc(u), x, y); }
  void set(const std::string& u, float x, float y, float z) const { glUniform3f(loc(u), x, y, z); }
  void set(const std::string& u, float x, float y, float z, float w) const { glUniform4f(loc(u), x, y, z, w); }
  void setMat3(const std::string& u, const float* column_major) const {
    glUniformMatrix3fv(loc(u), 1, GL_FALSE, column_major);
  }
  void setMat4(const std::string& u, const float* column_major) const {
    glUniformMatrix4fv(loc(u), 1, GL_FALSE, column_major);
  }
  const std::string& name() const { return name_; }
  // Forgets the GL name without deleting it, when its context cannot be made current: the context frees it.
  void abandon() { id_ = 0; }

 private:
  std::string name_;
  GLuint id_ = 0;
  std::map<std::string, GLint> locations_;
};

}  // namespace gso::render
