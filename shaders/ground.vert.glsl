#version 330 core
// A rectangle of the ground plane z = 0; four vertices from gl_VertexID (strip). The renderer tiles the
// ground as a 3 x 3 grid of rectangles sharing exact corners (no cracks): the centre, under the robot, with
// the shadowed variant, the rest without shadow taps.
uniform mat4 u_view_proj;
#ifdef GSO_SHADOWS
uniform mat4 u_light_view_proj;
#endif
uniform vec4 u_rect;  // [m] x0, y0, x1, y1

out vec3 v_world;
out vec4 v_light_pos;

void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1));
  vec4 world = vec4(mix(u_rect.xy, u_rect.zw, corner), 0.0, 1.0);
  v_world = world.xyz;
#ifdef GSO_SHADOWS
  v_light_pos = u_light_view_proj * world;
#else
  v_light_pos = vec4(0.0);
#endif
  gl_Position = u_view_proj * world;
}
