#version 330 core
#include "common.glsl"

in vec3 v_world;
in vec4 v_light_pos;

out vec4 frag_color;

const vec3 kTileLight = vec3(0.80, 0.78, 0.74);
const vec3 kTileDark = vec3(0.56, 0.58, 0.61);
const vec3 kLineColor = vec3(0.30, 0.31, 0.33);
const float kTile = 1.0;   // [m] checker square: one robot diameter, so rolling speed reads directly
const float kLine = 0.25;  // [m] fine grid spacing

// Box-filtered checker: the square wave integrated over the pixel footprint, so distant tiles blend to grey
// instead of aliasing into moire.
float checker(vec2 p) {
  vec2 w = max(abs(dFdx(p)), abs(dFdy(p))) + 1e-4;
  vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) - abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}

// Thin grid lines, faded out once they get narrower than a pixel.
float gridLines(vec2 p, float half_width) {
  vec2 fw = fwidth(p);
  vec2 d = abs(fract(p + 0.5) - 0.5);
  vec2 l = 1.0 - smoothstep(vec2(half_width) - fw, vec2(half_width) + fw, d);
  float visibility = 1.0 - smoothstep(0.3 * half_width, 2.0 * half_width, max(fw.x, fw.y));
  return max(l.x, l.y) * visibility;
}

void main() {
  vec2 p = v_world.xy;
  vec3 base = mix(kTileDark, kTileLight, checker(p / kTile));
  base = mix(base, kLineColor, 0.35 * gridLines(p / kLine, 0.02));
  base = mix(base, kLineColor, 0.7 * gridLines(p / kTile, 0.012));
  float shadow = shadowFactor(v_light_pos, 0.002);
  float spec;
  vec3 c = shade(toLinear(base), vec3(0.0, 0.0, 1.0), v_world, shadow, 16.0, 0.04, spec);
  frag_color = vec4(mix(toSrgb(c), u_fog_color, fogAmount(v_world)), 1.0);
}
