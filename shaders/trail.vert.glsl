#version 330 core
// The recent path as a ribbon just above the ground; a_age is 0 for the oldest point and 1 for the newest.
layout(location = 0) in vec3 a_position;
layout(location = 1) in float a_age;

uniform mat4 u_view_proj;

out float v_age;

void main() {
  v_age = a_age;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
