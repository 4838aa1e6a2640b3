#version 330 core
// Meshes of the robot (unit sphere or cylinder) placed by a per-draw model matrix.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;

uniform mat4 u_model;
uniform mat3 u_normal_matrix;  // inverse transpose of the model's upper 3x3 (cylinders scale unevenly)
uniform mat4 u_view_proj;
#ifdef GSO_SHADOWS
uniform mat4 u_light_view_proj;
#endif

out vec3 v_world;
out vec3 v_normal;
out vec3 v_local;  // position on the unit mesh: drives the body-fixed bands that make rotation visible
out vec4 v_light_pos;

void main() {
  vec4 world = u_model * vec4(a_position, 1.0);
  v_world = world.xyz;
  v_normal = u_normal_matrix * a_normal;
  v_local = a_position;
#ifdef GSO_SHADOWS
  v_light_pos = u_light_view_proj * world;
#else
  v_light_pos = vec4(0.0);
#endif
  gl_Position = u_view_proj * world;
}
