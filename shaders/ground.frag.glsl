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

// Box-filtered checker: the square wave integrated over the pixel footprint w, so distant tiles blend to grey
// instead of aliasing into moire.
float checker(vec2 p, vec2 w) {
  vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) - abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}

// Thin grid lines, faded out once they get narrower than a pixel; fw is fwidth(p).
float gridLines(vec2 p, vec2 fw, float half_width) {
  vec2 d = abs(fract(p + 0.5) - 0.5);
  vec2 l = 1.0 - smoothstep(vec2(half_width) - fw, vec2(half_width) + fw, d);
  float visibility = 1.0 - smoothstep(0.3 * half_width, 2.0 * half_width, max(fw.x, fw.y));
  return max(l.x, l.y) * visibility;
}

void main() {
  // The three patterns are the world position scaled, so one pair of derivatives serves them all (llvmpipe
  // runs every fragment operation on the CPU: the ground covers most of each frame).
  vec2 p = v_world.xy;
  vec2 ax = abs(dFdx(p)), ay = abs(dFdy(p));
  vec2 footprint = max(ax, ay) + 1e-4;
  vec2 fw = ax + ay;
  vec3 base = mix(kTileDark, kTileLight, checker(p / kTile, footprint / kTile));
  base = mix(base, kLineColor, 0.35 * gridLines(p / kLine, fw / kLine, 0.02));
  base = mix(base, kLineColor, 0.7 * gridLines(p / kTile, fw / kTile, 0.012));
  float shadow = shadowFactor(v_light_pos, 0.002);
  // shade() of common.glsl for the normal +z and shininess 16, with the distance to the eye shared with fog.
  vec3 to_eye = u_eye - v_world;
  float dist = length(to_eye);
  vec3 h = normalize(u_light_dir + to_eye / dist);
  float diff = max(u_light_dir.z, 0.0);
  float s = max(h.z, 0.0);
  s *= s;
  s *= s;
  s *= s;
  s *= s;
  float spec = diff > 0.0 ? s * 0.04 * shadow : 0.0;
  vec3 lin = toLinear(base);
  vec3 c = lin * kSkyAmbient + shadow * diff * lin * kLightColor + spec * kLightColor;
  frag_color = vec4(mix(toSrgb(c), u_fog_color, smoothstep(u_fog_range.x, u_fog_range.y, dist)), 1.0);
}
