#version 330 core
in vec4 v_far;

uniform vec3 u_eye;
uniform vec3 u_horizon_color;  // sRGB, also the fog colour
uniform vec3 u_zenith_color;   // sRGB

out vec4 frag_color;

void main() {
  vec3 dir = normalize(v_far.xyz / v_far.w - u_eye);
  float t = sqrt(clamp(dir.z, 0.0, 1.0));
  frag_color = vec4(mix(u_horizon_color, u_zenith_color, t), 1.0);
}
