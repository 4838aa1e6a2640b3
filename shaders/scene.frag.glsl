#version 330 core
#include "common.glsl"

in vec3 v_world;
in vec3 v_normal;
in vec3 v_local;
in vec4 v_light_pos;

uniform vec4 u_color;       // sRGB colour and opacity
uniform int u_pattern;      // 0 plain, 1 sphere shell (3 great circles), 2 barrel shell (stripes, rims)
uniform float u_rim;        // extra opacity at grazing angles, so a thin translucent shell shows its outline
uniform float u_shininess;  // Blinn-Phong exponent

out vec4 frag_color;

// Anti-aliased band of half width w around value 0 (width measured in the units of x).
float band(float x, float w) {
  float fw = max(fwidth(x), 1e-5);
  return 1.0 - smoothstep(w - fw, w + fw, abs(x));
}

void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;  // the far inside of a translucent shell, seen through the near side
  vec3 base = u_color.rgb;
  float alpha = u_color.a;
  float marks = 0.0;
  if (u_pattern == 1) {
    vec3 l = normalize(v_local);
    marks = max(max(band(l.x, 0.018), band(l.y, 0.018)), band(l.z, 0.018));
  } else if (u_pattern == 2) {
    float r = length(v_local.xy);
    float angle = atan(v_local.y, v_local.x) * (8.0 / 6.2831853);
    float side = 1.0 - step(0.999, abs(v_local.z));
    float stripes = band(fract(angle + 0.5) - 0.5, 0.06) * side;
    float rims = max(band(abs(v_local.z) - 0.985, 0.015) * side, band(r - 0.97, 0.02) * (1.0 - side));
    marks = max(max(stripes, rims), band(v_local.z, 0.012) * side);
  }
  base = mix(base, base * 0.35, marks);
  alpha = mix(alpha, max(alpha, 0.75), marks);

  vec3 view = normalize(u_eye - v_world);
  float grazing = 1.0 - abs(dot(n, view));
  alpha = mix(alpha, 1.0, u_rim * grazing * grazing * grazing);

  // Translucent surfaces do not take the translucent shadow: it would be their own.
  float bias = 0.0015;
  float shadow = shadowFactor(v_light_pos, bias);
  float spec;
  vec3 c = shade(toLinear(base), n, v_world, shadow, u_shininess, 0.5, spec);
  alpha = min(1.0, alpha + spec);
  frag_color = vec4(mix(toSrgb(c), u_fog_color, fogAmount(v_world)), alpha);
}
