// Lighting, shadow and fog helpers shared by scene.frag.glsl and ground.frag.glsl (textually included).
// Colours arrive in sRGB; lighting is done in (approximately) linear light and converted back at the end.
// GSO_SHADOWS is defined by the renderer when shadows are on: llvmpipe executes both sides of a branch under
// a mask, so a uniform switch would still pay for every shadow tap; a compile-time switch does not.

#ifdef GSO_SHADOWS
uniform sampler2DShadow u_shadow_opaque;       // depth of opaque casters seen from the light
uniform sampler2DShadow u_shadow_translucent;  // depth of translucent casters (shells)
uniform float u_translucent_strength;          // fraction of light a translucent shell blocks, [0, 1]
#endif
uniform vec3 u_light_dir;                      // unit vector towards the light, world
uniform vec3 u_eye;                            // camera position, world [m]
uniform vec3 u_fog_color;                      // sRGB, equals the sky's horizon so the ground fades into it
uniform vec2 u_fog_range;                      // [m] distance where fog starts and where it is complete

const vec3 kLightColor = vec3(1.0, 0.97, 0.92);
const vec3 kSkyAmbient = vec3(0.34, 0.37, 0.42);
const vec3 kGroundAmbient = vec3(0.20, 0.19, 0.17);

// Gamma 2 instead of 2.2: sqrt and a square are far cheaper than pow on llvmpipe, and look the same here.
vec3 toLinear(vec3 c) { return c * c; }
vec3 toSrgb(vec3 c) { return sqrt(clamp(c, 0.0, 1.0)); }

// Percentage-closer filtering: four bilinear compare taps 1.25 texels off centre cover a 4 x 4 texel tent,
// a soft penumbra of about 2 cm, without the noise of random sampling (and deterministic).
float shadowFactor(vec4 light_clip, float bias) {
#ifdef GSO_SHADOWS
  vec3 p = light_clip.xyz / light_clip.w * 0.5 + 0.5;
  vec2 texel = 1.25 / vec2(textureSize(u_shadow_opaque, 0));
  float ref = p.z - bias;
  float lit = texture(u_shadow_opaque, vec3(p.xy + vec2(-texel.x, -texel.y), ref)) +
              texture(u_shadow_opaque, vec3(p.xy + vec2(texel.x, -texel.y), ref)) +
              texture(u_shadow_opaque, vec3(p.xy + vec2(-texel.x, texel.y), ref)) +
              texture(u_shadow_opaque, vec3(p.xy + vec2(texel.x, texel.y), ref));
  float through = texture(u_shadow_translucent, vec3(p.xy, ref));
  float s = 0.25 * lit * (1.0 - u_translucent_strength * (1.0 - through));
  // Outside the light's box (clamped edge texels) everything is lit.
  bool inside = all(greaterThan(p, vec3(0.0))) && all(lessThan(p, vec3(1.0)));
  return inside ? s : 1.0;
#else
  return 1.0;
#endif
}

// Blinn-Phong with a hemispherical ambient term; `base` is linear.
vec3 shade(vec3 base, vec3 n, vec3 pos, float shadow, float shininess, float spec_strength, out float spec) {
  vec3 v = normalize(u_eye - pos);
  vec3 h = normalize(u_light_dir + v);
  float diff = max(dot(n, u_light_dir), 0.0);
  spec = diff > 0.0 ? pow(max(dot(n, h), 0.0), shininess) * spec_strength * shadow : 0.0;
  vec3 ambient = base * mix(kGroundAmbient, kSkyAmbient, 0.5 + 0.5 * n.z);
  return ambient + shadow * diff * base * kLightColor + spec * kLightColor;
}

float fogAmount(vec3 pos) {
  return smoothstep(u_fog_range.x, u_fog_range.y, distance(pos, u_eye));
}
