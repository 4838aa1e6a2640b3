#version 330 core
// One triangle covering the screen, generated from gl_VertexID (no vertex buffer). The far-plane point under
// each vertex is unprojected here; the homogeneous point interpolates exactly (w = 1 on screen), which
// saves a matrix product per pixel.
uniform mat4 u_inv_view_proj;

out vec4 v_far;

void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_far = u_inv_view_proj * vec4(p, 1.0, 1.0);
  // On the far plane: drawn after the opaques, so the early depth test skips every covered pixel.
  gl_Position = vec4(p, 1.0, 1.0);
}
