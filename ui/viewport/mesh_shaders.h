#pragma once
// The GLSL sources of MeshRenderer: background, clay-shaded mesh (with an optional
// wireframe and influence heat map) and ground grid. kColorGlsl is prepended to every
// fragment shader by buildGlProgram() (gl_program.h).

namespace posemls::ui::shaders {

// Shared GLSL: colour handling. Lighting is done in linear light; each program writes
// display-referred sRGB itself, so the framebuffer needs no sRGB capability.
inline constexpr const char* kColorGlsl = R"(
vec3 srgbToLinear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 linearToSrgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }
// Narkowicz's fit of the ACES filmic curve: soft highlights, keeps mid-tones.
// Blue (0) through cyan, green and yellow to red (1): a weight's heat map, sRGB.
vec3 heatMap(float t) {
  t = clamp(t, 0.0, 1.0);
  return clamp(vec3(1.5 - abs(4.0 * t - 3.0), 1.5 - abs(4.0 * t - 2.0), 1.5 - abs(4.0 * t - 1.0)), 0.0, 1.0) * 0.9 + 0.05;
}
vec3 toneMap(vec3 x) { return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0); }
)";

// A full-screen triangle from gl_VertexID with a vertical gradient and a faint vignette.
inline constexpr const char* kBackgroundVertex = R"(#version 330 core
out vec2 vUv;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  vUv = p;
  gl_Position = vec4(2.0 * p - 1.0, 0.0, 1.0);
}
)";

inline constexpr const char* kBackgroundFragment = R"(
in vec2 vUv;
out vec4 fragColor;
uniform vec3 uTop;     // sRGB
uniform vec3 uBottom;  // sRGB
void main() {
  vec3 top = srgbToLinear(uTop), bottom = srgbToLinear(uBottom);
  vec3 c = mix(bottom, top, smoothstep(0.0, 1.0, vUv.y));
  vec2 d = vUv - vec2(0.5, 0.55);
  c *= 1.0 - 0.35 * dot(d, d);
  fragColor = vec4(linearToSrgb(c), 1.0);
}
)";

inline constexpr const char* kMeshVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aInfluence;
uniform mat4 uView;        // rigid, so its 3x3 part also maps normals
uniform mat4 uProjection;
out vec3 vViewPosition;
out vec3 vViewNormal;
out float vInfluence;
void main() {
  vInfluence = aInfluence;
  vec4 p = uView * vec4(aPosition, 1.0);
  vViewPosition = p.xyz;
  vViewNormal = mat3(uView) * aNormal;
  gl_Position = uProjection * p;
}
)";

// The same, feeding the fragment shader directly when no wireframe is drawn: a geometry
// stage is dear on software OpenGL (llvmpipe runs it serially: it was most of a frame at
// 700k vertices), so the solid view goes without one.
inline constexpr const char* kMeshVertexSolid = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in float aInfluence;
uniform mat4 uView;
uniform mat4 uProjection;
out vec3 gViewPosition;
out vec3 gViewNormal;
out float gInfluence;
noperspective out vec3 gEdgeDistance;
flat out float gSmallestHeight;
void main() {
  gInfluence = aInfluence;
  vec4 p = uView * vec4(aPosition, 1.0);
  gViewPosition = p.xyz;
  gViewNormal = mat3(uView) * aNormal;
  gEdgeDistance = vec3(1e6);
  gSmallestHeight = 1e6;
  gl_Position = uProjection * p;
}
)";

// Passes triangles through and gives each corner its distance in pixels to the opposite
// edge; interpolated without perspective, the minimum is the distance to the nearest edge.
inline constexpr const char* kMeshGeometry = R"(#version 330 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in vec3 vViewPosition[];
in vec3 vViewNormal[];
in float vInfluence[];
out float gInfluence;
out vec3 gViewPosition;
out vec3 gViewNormal;
noperspective out vec3 gEdgeDistance;
flat out float gSmallestHeight;  // the triangle's, in pixels: small triangles get fainter lines
uniform vec2 uViewportSize;
void main() {
  vec2 p[3];
  bool inFront = true;
  for (int i = 0; i < 3; ++i) {
    vec4 c = gl_in[i].gl_Position;
    inFront = inFront && c.w > 1e-6;
    p[i] = 0.5 * uViewportSize * c.xy / max(c.w, 1e-6);
  }
  vec2 e1 = p[1] - p[0], e2 = p[2] - p[0];
  float twiceArea = abs(e1.x * e2.y - e1.y * e2.x);
  vec3 lengths = vec3(length(p[2] - p[1]), length(e2), length(e1));
  vec3 heights = inFront ? twiceArea / max(lengths, vec3(1e-6)) : vec3(1e6);
  for (int i = 0; i < 3; ++i) {
    gViewPosition = vViewPosition[i];
    gViewNormal = vViewNormal[i];
    gInfluence = vInfluence[i];
    gSmallestHeight = min(heights.x, min(heights.y, heights.z));
    gEdgeDistance = inFront ? vec3(i == 0 ? heights.x : 0.0, i == 1 ? heights.y : 0.0, i == 2 ? heights.z : 0.0)
                            : vec3(1e6);
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
)";

// Studio lighting in view space, so the model is always lit from the camera's side:
// a warm key from the upper left, a cool fill from the right, a rim from behind, and a
// hemisphere ambient keyed to world up. Clay: diffuse with a soft, weak highlight.
inline constexpr const char* kMeshFragment = R"(
in vec3 gViewPosition;
in vec3 gViewNormal;
in float gInfluence;
noperspective in vec3 gEdgeDistance;
flat in float gSmallestHeight;
out vec4 fragColor;
uniform vec3 uAlbedo;      // sRGB
uniform bool uInfluence;   // colour by gInfluence in [0, 1] (a heat map) instead of uAlbedo
uniform vec3 uUpView;      // world +Y in view space
uniform bool uWireframe;
uniform vec3 uWireColor;   // sRGB

vec3 light(vec3 n, vec3 v, vec3 albedo, vec3 dir, vec3 color, float specular) {
  vec3 l = normalize(dir);
  float ndl = max(dot(n, l), 0.0);
  vec3 h = normalize(l + v);
  float spec = specular * pow(max(dot(n, h), 0.0), 24.0) * ndl;
  return color * (albedo * ndl + vec3(spec));
}

void main() {
  vec3 n = normalize(gViewNormal);
  if (!gl_FrontFacing) n = -n;  // open meshes show their inside lit, not black
  vec3 v = normalize(-gViewPosition);
  vec3 albedo = srgbToLinear(uInfluence ? heatMap(gInfluence) : uAlbedo);

  float up = dot(n, normalize(uUpView));
  vec3 sky = vec3(0.17, 0.19, 0.23), ground = vec3(0.06, 0.055, 0.05);
  vec3 c = albedo * mix(ground, sky, 0.5 + 0.5 * up);
  c += light(n, v, albedo, vec3(-0.65, 0.60, 0.45), vec3(1.00, 0.94, 0.86) * 1.45, 0.14);
  c += light(n, v, albedo, vec3(0.85, 0.05, 0.35), vec3(0.55, 0.64, 0.80) * 0.22, 0.03);
  c += light(n, v, albedo, vec3(0.30, 0.50, -0.90), vec3(1.00, 0.98, 0.95) * 1.1, 0.0);
  float fresnel = pow(1.0 - max(dot(n, v), 0.0), 4.0);
  c += 0.05 * fresnel * sky;

  vec3 shaded = linearToSrgb(toneMap(c));
  if (uWireframe) {
    float d = min(gEdgeDistance.x, min(gEdgeDistance.y, gEdgeDistance.z));
    float line = exp2(-1.6 * d * d);  // about a pixel wide, anti-aliased
    // Where triangles are a few pixels across their edges would paint the surface solid.
    float density = mix(0.55, 1.0, smoothstep(2.0, 8.0, gSmallestHeight));
    shaded = mix(shaded, uWireColor, 0.8 * line * density);
  }
  fragColor = vec4(shaded, 1.0);
}
)";

// A square on the ground plane; the fragment shader draws an anti-aliased grid on it
// that fades with distance and where its lines crowd, axis lines, and a contact shadow.
inline constexpr const char* kGroundVertex = R"(#version 330 core
uniform mat4 uViewProjection;
uniform vec3 uCenter;
uniform float uHalfSize;
out vec3 vWorld;
void main() {
  vec2 corner = vec2(float(gl_VertexID & 1), float((gl_VertexID >> 1) & 1)) * 2.0 - 1.0;
  vWorld = uCenter + vec3(corner.x, 0.0, corner.y) * uHalfSize;
  gl_Position = uViewProjection * vec4(vWorld, 1.0);
}
)";

inline constexpr const char* kGroundFragment = R"(
in vec3 vWorld;
out vec4 fragColor;
uniform vec3 uCenter;
uniform float uHalfSize;
uniform float uSpacing;
uniform vec2 uShadowCenter;
uniform vec2 uShadowRadii;

// Coverage of lines at integer values of `coord`, about `width` pixels wide.
float gridLines(vec2 coord, float width) {
  vec2 d = fwidth(coord);
  vec2 g = abs(fract(coord - 0.5) - 0.5) / max(d, vec2(1e-6));
  float cover = 1.0 - clamp(min(g.x, g.y) - 0.5 * width + 0.5, 0.0, 1.0);
  return cover * (1.0 - smoothstep(0.12, 0.4, max(d.x, d.y)));  // fade where lines crowd
}

float axisLine(float coord, float width) {
  float d = fwidth(coord);
  return 1.0 - clamp(abs(coord) / max(d, 1e-6) - 0.5 * width + 0.5, 0.0, 1.0);
}

void main() {
  vec2 p = vWorld.xz;
  float fade = 1.0 - smoothstep(0.05, 0.6, length(p - uCenter.xz) / uHalfSize);
  float minor = gridLines(p / uSpacing, 1.0) * 0.07;
  float major = gridLines(p / (10.0 * uSpacing), 1.4) * 0.20;
  vec4 lines = vec4(vec3(0.62, 0.64, 0.67), max(minor, major));
  float ax = axisLine(p.y / uSpacing, 1.6) * 0.45;  // the X axis (z = 0), red
  float az = axisLine(p.x / uSpacing, 1.6) * 0.45;  // the Z axis (x = 0), blue
  lines = mix(lines, vec4(0.78, 0.33, 0.33, 1.0), ax);
  lines = mix(lines, vec4(0.33, 0.48, 0.85, 1.0), az);
  lines.a = max(lines.a, max(ax, az));
  lines.a *= fade;

  float shadow = 0.0;
  if (uShadowRadii.x > 0.0) {
    float r = length((p - uShadowCenter) / uShadowRadii);
    shadow = 0.6 * (1.0 - smoothstep(0.0, 1.0, r)) * (1.0 - smoothstep(0.0, 1.0, r));
  }
  // Lines over the shadow, both over what is behind (blending: alpha, 1 - alpha).
  float alpha = lines.a + shadow * (1.0 - lines.a);
  vec3 color = alpha > 0.0 ? lines.rgb * lines.a / alpha : vec3(0.0);
  fragColor = vec4(color, alpha);
}
)";

}  // namespace posemls::ui::shaders
