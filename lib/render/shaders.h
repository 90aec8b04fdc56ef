#pragma once
// GLSL 330 core sources of the renderer's three programs. Private to lib/render.
//
// Colour pipeline: material and light colours arrive LINEAR (converted from sRGB on the
// CPU); lighting happens in linear space; the lit shader ends with a soft shoulder above
// 0.8 (so highlights do not clip hard) and the exact sRGB transfer function, writing 8-bit
// sRGB into a plain RGBA8 target. The background shader writes its sRGB gradient directly.

#include <string>

namespace guidesim::render {

// Depth-only pass into the shadow map (orthographic, from the shadow light).
inline constexpr const char* kDepthVertexShader = R"glsl(
#version 330 core
layout(location = 0) in vec3 aPosition;
uniform mat4 uWorldFromBody;
uniform mat4 uClipFromWorld;
void main() { gl_Position = uClipFromWorld * (uWorldFromBody * vec4(aPosition, 1.0)); }
)glsl";

inline constexpr const char* kDepthFragmentShader = R"glsl(
#version 330 core
void main() {}
)glsl";

// Full-screen triangle (no vertex buffer: gl_VertexID 0, 1, 2) with a vertical gradient.
inline constexpr const char* kBackgroundVertexShader = R"glsl(
#version 330 core
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
)glsl";

inline constexpr const char* kBackgroundFragmentShader = R"glsl(
#version 330 core
uniform vec3 uBackgroundTop;      // sRGB
uniform vec3 uBackgroundBottom;   // sRGB
uniform float uViewportHeight;    // pixels
out vec4 fragColor;
void main() {
  float t = clamp(gl_FragCoord.y / uViewportHeight, 0.0, 1.0);   // 0 at the bottom row
  fragColor = vec4(mix(uBackgroundBottom, uBackgroundTop, t), 1.0);
}
)glsl";

inline constexpr const char* kLitVertexShader = R"glsl(
#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
uniform mat4 uWorldFromBody;      // rigid: its 3x3 part also maps normals
uniform mat4 uClipFromWorld;
out vec3 vWorldPosition;
out vec3 vWorldNormal;
void main() {
  vec4 world = uWorldFromBody * vec4(aPosition, 1.0);
  vWorldPosition = world.xyz;
  vWorldNormal = mat3(uWorldFromBody) * aNormal;
  gl_Position = uClipFromWorld * world;
}
)glsl";

inline constexpr const char* kLitFragmentShader = R"glsl(
#version 330 core
in vec3 vWorldPosition;
in vec3 vWorldNormal;
out vec4 fragColor;

const int kMaxLights = 8;
uniform int uLightCount;                  // directional and point lights
uniform int uLightIsPoint[kMaxLights];
uniform vec3 uLightRadiance[kMaxLights];  // linear colour * intensity
uniform vec3 uLightVector[kMaxLights];    // directional: unit vector towards the light;
                                          // point: world position
uniform vec3 uAmbient;                    // sum of the ambient lights, linear
uniform int uShadowLight;                 // index into the lights above, or -1

uniform sampler2DShadow uShadowMap;
uniform mat4 uShadowFromWorld;            // world -> [0,1]^3 of the shadow map
uniform float uShadowNormalOffset;        // receiver offset along the normal (unit: m)
uniform float uShadowKernelRadius;        // Poisson kernel radius (unit: shadow map uv)

uniform vec3 uCameraPosition;
uniform vec3 uBaseColor;                  // linear
uniform vec3 uCheckerColor;               // linear
uniform int uChecker;
uniform float uCheckerSize;               // (unit: m)
uniform mat4 uCheckerFromWorld;           // the frame the checkerboard is fixed in
uniform float uSpecular;
uniform float uShininess;

uniform vec3 uBackgroundTop;              // sRGB, for the fog colour
uniform vec3 uBackgroundBottom;
uniform float uViewportHeight;
uniform vec2 uFogRange;                   // start, end distance from the camera; end 0 = none

vec3 SrgbToLinear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), c));
}
vec3 LinearToSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
// Identity below 0.8, then an exponential shoulder towards 1 (C1 at the knee).
vec3 Shoulder(vec3 c) {
  vec3 over = max(c - 0.8, 0.0);
  return min(c, 0.8) + 0.2 * (1.0 - exp(-over / 0.2));
}

// Box-filtered checkerboard (0 or 1 squares) of p measured in squares, filter width w from
// the screen-space derivatives, so distant squares fade to grey, not to moire.
float FilteredChecker(vec2 p, vec2 w) {
  w += 1e-4;
  vec2 i = 2.0 * (abs(fract((p - 0.5 * w) * 0.5) - 0.5) -
                  abs(fract((p + 0.5 * w) * 0.5) - 0.5)) / w;
  return 0.5 - 0.5 * i.x * i.y;
}

const int kTaps = 12;
const vec2 kPoisson[kTaps] = vec2[](
    vec2(-0.840, -0.074), vec2(0.962, -0.195), vec2(0.185, -0.893), vec2(-0.203, 0.621),
    vec2(-0.326, -0.406), vec2(-0.696, 0.457), vec2(0.473, -0.480), vec2(0.519, 0.767),
    vec2(0.507, 0.064), vec2(0.896, 0.412), vec2(-0.322, -0.933), vec2(-0.792, -0.598));

// Fraction of the shadow light reaching p: Poisson taps, each a hardware 2x2 PCF lookup.
// llvmpipe runs both sides of an `if` under a lane mask, but leaves a loop once no lane
// wants another pass, so the savings below are written as loop counts: points outside the
// map or facing away take no taps, and when the four outer taps agree (fully lit or fully
// in shadow, most of the picture) the other eight are skipped.
float ShadowTap(vec3 s, int i) {
  return textureLod(uShadowMap, vec3(s.xy + kPoisson[i] * uShadowKernelRadius, s.z), 0.0);
}
float ShadowFactor(vec3 p, vec3 n, vec3 l, float ndl, bool casts) {
  float sin_theta = sqrt(max(1.0 - ndl * ndl, 0.0));
  vec3 q = p + n * uShadowNormalOffset * (0.5 + sin_theta);
  vec3 s = (uShadowFromWorld * vec4(q, 1.0)).xyz;
  bool inside = casts && ndl > 0.0 && s.x > 0.0 && s.x < 1.0 && s.y > 0.0 && s.y < 1.0;
  // Receivers beyond the far plane (the ground under the casters) compare at 1.0: shadowed
  // where a caster was drawn, lit where the map kept its clear value.
  s.z = min(s.z, 1.0);
  int first = inside ? 4 : 0;
  float sum = 0.0;
  for (int i = 0; i < first; ++i) sum += ShadowTap(s, i);
  int count = (sum == 0.0 || sum == 4.0) ? first : kTaps;
  for (int i = first; i < count; ++i) sum += ShadowTap(s, i);
  return inside ? sum / float(count) : 1.0;
}

void main() {
  vec3 n = normalize(vWorldNormal);
  if (!gl_FrontFacing) n = -n;
  vec3 p = vWorldPosition;
  vec3 v = normalize(uCameraPosition - p);

  // Checker coordinates in the two axes most perpendicular to the normal. The filter width
  // comes from the 3D position's derivatives (taken in uniform control flow), which stay
  // smooth where a curved surface switches from one pair of axes to another.
  vec3 pc = (uCheckerFromWorld * vec4(p, 1.0)).xyz / uCheckerSize;
  vec3 wc = max(abs(dFdx(pc)), abs(dFdy(pc)));
  vec3 nc = abs(mat3(uCheckerFromWorld) * n);
  bool x_major = nc.x >= nc.y && nc.x >= nc.z, y_major = !x_major && nc.y >= nc.z;
  vec2 uv = x_major ? pc.yz : (y_major ? pc.zx : pc.xy);
  vec2 uv_width = x_major ? wc.yz : (y_major ? wc.zx : wc.xy);
  float checker = FilteredChecker(uv, uv_width);
  vec3 albedo = uChecker != 0 ? mix(uBaseColor, uCheckerColor, checker) : uBaseColor;

  // Hemispheric ambient: full from the sky above, a darker bounce from below.
  vec3 color = albedo * uAmbient * mix(0.55, 1.0, 0.5 + 0.5 * n.y);
  for (int i = 0; i < uLightCount; ++i) {
    vec3 l;
    vec3 radiance = uLightRadiance[i];
    if (uLightIsPoint[i] != 0) {
      vec3 d = uLightVector[i] - p;
      float d2 = max(dot(d, d), 1e-4);
      l = d * inversesqrt(d2);
      radiance /= d2;                       // inverse-square falloff
    } else {
      l = uLightVector[i];
    }
    float ndl = dot(n, l);
    radiance *= ShadowFactor(p, n, l, ndl, i == uShadowLight);
    ndl = max(ndl, 0.0);
    vec3 h = normalize(l + v);
    float spec = uSpecular * pow(max(dot(n, h), 0.0), uShininess) * min(1.0, 4.0 * ndl);
    color += radiance * (albedo * ndl + vec3(spec));
  }
  color = Shoulder(color);

  // Written as a loop of 0 or 1 passes so llvmpipe really skips it (see ShadowFactor).
  int fog_passes = uFogRange.y > 0.0 ? 1 : 0;
  for (int k = 0; k < fog_passes; ++k) {
    float t = clamp(gl_FragCoord.y / uViewportHeight, 0.0, 1.0);
    vec3 fog = SrgbToLinear(mix(uBackgroundBottom, uBackgroundTop, t));
    float f = smoothstep(uFogRange.x, uFogRange.y, length(uCameraPosition - p));
    color = mix(color, fog, f);
  }
  fragColor = vec4(LinearToSrgb(color), 1.0);
}
)glsl";

// --- Debug overlays (overlay.h) ------------------------------------------------------------
// Unlit, colours in sRGB written as they are. Both vertex shaders expand their geometry in
// screen space (pixels) so widths do not depend on the distance; every vertex carries the
// world points it needs, so nothing but the camera comes from uniforms.
// The start of both overlay vertex shaders (OverlayVertexShader() puts them together).
inline constexpr const char* kOverlayCommon = R"glsl(
#version 330 core
uniform mat4 uClipFromWorld;
uniform vec3 uCameraPosition;
uniform float uDepthPull;      // pull points this fraction of the way to the camera
uniform vec2 uViewport;        // pixels
vec4 ToClip(vec3 p) { return uClipFromWorld * vec4(mix(p, uCameraPosition, uDepthPull), 1.0); }
float Front(vec4 c) { return c.z + c.w; }   // >= 0 in front of the near plane
vec2 ToScreen(vec4 c) { return (c.xy / c.w * 0.5 + 0.5) * uViewport; }
vec2 Perp(vec2 d) { return vec2(-d.y, d.x); }
vec2 Dir(vec2 from, vec2 to, vec2 fallback) {
  vec2 d = to - from;
  float l = length(d);
  return l > 1e-4 ? d / l : fallback;
}
// Clips segment (a, b) to the near plane; false when it lies wholly behind it.
bool ClipSegment(inout vec4 a, inout vec4 b, out bool moved_a, out bool moved_b) {
  float fa = Front(a), fb = Front(b);
  moved_a = fa < 0.0;
  moved_b = fb < 0.0;
  if (moved_a && moved_b) return false;
  vec4 a0 = a;
  if (moved_a) a = mix(a, b, min(fa / (fa - fb) + 1e-4, 1.0));
  if (moved_b) b = mix(b, a0, min(fb / (fb - fa) + 1e-4, 1.0));
  return true;
}
// Moves clip position c by `pixels` on the screen, keeping its depth.
vec4 Shift(vec4 c, vec2 pixels) { return c + vec4(pixels * 2.0 / uViewport * c.w, 0.0, 0.0); }
)glsl";

// Polyline segments as quads with miter joins (overlay.h, OverlayLineVertex). A joint's two
// quads compute its miter from the same three points by the same code, so they meet exactly.
inline constexpr const char* kOverlayLineVertexMain = R"glsl(
layout(location = 0) in vec3 aPrev;
layout(location = 1) in vec3 aA;
layout(location = 2) in vec3 aB;
layout(location = 3) in vec3 aNext;
layout(location = 4) in vec3 aShape;   // 0 at A / 1 at B, side, half width (px)
layout(location = 5) in vec3 aColor;
flat out vec3 vColor;
void main() {
  vColor = aColor;
  vec4 ca = ToClip(aA), cb = ToClip(aB);
  bool moved_a, moved_b;
  if (!ClipSegment(ca, cb, moved_a, moved_b)) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);   // outside the clip volume: culled
    return;
  }
  bool at_b = aShape.x > 0.5;
  // The joint this vertex sits at, and its neighbours before and after it.
  vec4 c_in, c_joint, c_out;
  bool has_in, has_out, cap_in, cap_out;
  if (at_b) {
    c_in = ca;
    c_joint = cb;
    c_out = ToClip(aNext);
    has_in = true;
    cap_out = !moved_b && all(equal(aNext, aB));
    has_out = !moved_b && !cap_out && Front(c_out) > 0.0;
    cap_in = false;
  } else {
    c_in = ToClip(aPrev);
    c_joint = ca;
    c_out = cb;
    has_out = true;
    cap_in = !moved_a && all(equal(aPrev, aA));
    has_in = !moved_a && !cap_in && Front(c_in) > 0.0;
    cap_out = false;
  }
  vec2 s = ToScreen(c_joint);
  vec2 d_seg = Dir(ToScreen(ca), ToScreen(cb), vec2(1.0, 0.0));
  vec2 d_in = has_in ? Dir(ToScreen(c_in), s, d_seg) : d_seg;
  vec2 d_out = has_out ? Dir(s, ToScreen(c_out), d_seg) : d_seg;
  float hw = aShape.z;
  vec2 t = d_in + d_out;
  vec2 m = Perp(d_out);
  float len = hw;
  if (length(t) > 1e-3) {
    m = Perp(normalize(t));
    len = hw / max(dot(m, Perp(d_out)), 0.4);   // miter, limited at sharp corners
  }
  vec2 offset = aShape.y * len * m;
  if (cap_in) offset -= hw * d_seg;    // square caps at the ends of the polyline
  if (cap_out) offset += hw * d_seg;
  gl_Position = Shift(c_joint, offset);
}
)glsl";

// Discs, arrowheads and arrow shafts anchored at a world point (overlay.h,
// OverlaySpriteVertex).
inline constexpr const char* kOverlaySpriteVertexMain = R"glsl(
layout(location = 0) in vec3 aAnchor;
layout(location = 1) in vec3 aOther;
layout(location = 2) in vec4 aOffset;
layout(location = 3) in vec4 aSize;
layout(location = 4) in vec3 aColor;
uniform float uPixelsPerMetre;   // at clip w = 1 (unit: px/m)
flat out vec3 vColor;
void main() {
  vColor = aColor;
  vec4 ca = ToClip(aAnchor), co = ToClip(aOther);
  bool moved_a, moved_o;
  if (!ClipSegment(ca, co, moved_a, moved_o)) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);
    return;
  }
  vec2 sa = ToScreen(ca), so = ToScreen(co);
  float screen_length = length(sa - so);
  vec2 along = Dir(so, sa, vec2(1.0, 0.0));
  float r = max(aSize.x * uPixelsPerMetre / ca.w, aSize.y);
  if (aSize.z > 0.0) r = min(r, aSize.z * screen_length);
  vec2 o = aOffset.xy * r + aOffset.zw;
  o.x -= aSize.w * screen_length;
  gl_Position = Shift(ca, along * o.x + Perp(along) * o.y);
}
)glsl";

inline constexpr const char* kOverlayFragmentShader = R"glsl(
#version 330 core
flat in vec3 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(vColor, 1.0); }
)glsl";

inline std::string OverlayVertexShader(const char* main_part) {
  return std::string(kOverlayCommon) + main_part;
}

}  // namespace guidesim::render
