// The particle pass renders into three targets (see viewport_widget.cpp):
//   0  the scene: background, ground, bodies and the opacity-blended layers, premultiplied
//      "over" (c*a, a); its alpha channel holds the transmittance of the blended layers
//   1  the additive (flame) light A = sum of c_i w_i (half float), dimmed by blended sprites in front
//   2  the flame's optical weight W = sum of w_i (half float), dimmed the same way
// where w_i = fraction * gain * sprite profile. One blend state (ONE, ONE_MINUS_SRC_ALPHA for
// colour; ZERO, ONE_MINUS_SRC_ALPHA for alpha) serves both kinds: a blended sprite writes
// (c*a, a) to target 0 and (0, a) to targets 1 and 2, so it hides what is behind it in all three;
// an additive sprite writes (0, 0) to target 0 and adds its light and weight to 1 and 2. All
// layers of all tracers therefore go back to front in one draw, and a smoke puff in front of a
// flame really hides it.
//
// The particle stages are compiled two ways. With POINT_SPRITES defined a sprite is one GL point
// of the sprite's projected size (gl_PointSize) and the fragment stage reads its position in the
// sprite from gl_PointCoord; the draw enlarges the viewport by a guard band so that sprites whose
// centre lies just outside the frame still show their visible part (points are clipped by their
// centre). Without it a sprite is one instanced triangle around its circle, camera-facing in
// world space: for sprites larger than the implementation's largest point (a camera close to
// the smoke), or when points are turned off.
//
// The resolve pass then tones the flame light the way an emitting and absorbing gas does: thin
// flame adds linearly (A), thick flame saturates towards the colour of its emitters (A / W, the
// emission-weighted mean colour) instead of summing to white. The optical weight is compressed
// by a shoulder g(W): g(W) = W up to the knee, then it bends over towards a ceiling a little above
// 1, so the output is A * g(W) / W, per channel clamped at 1. An optically thick flame therefore
// shows the colour of its emitters at full strength (the radiance of a thick emitter tends to its
// source function): the body keeps the colour of its temperature ramp, hotter cores read brighter
// and more yellow, and only white-hot emitters turn white.
#include "shaders.h"

namespace pyro::app::shaders {

const char* const kParticleVertex = R"(#version 330 core
#ifndef POINT_SPRITES
layout(location = 0) in vec2 aCorner;     // corner of the triangle around the unit circle
#endif
layout(location = 1) in vec3 iPosition;   // m
layout(location = 2) in vec3 iFraction;   // fuel, flame, smoke mass fractions
layout(location = 3) in vec2 iTempSeed;   // temperature K, per-tracer seed [0,1)
layout(location = 4) in uint iLayer;      // which of the layers this sprite draws
layout(location = 5) in float iKeyLight;  // the key light's share at the tracer (nodes/render.h)

uniform mat4 uViewProj;
uniform vec3 uCamRight;
uniform vec3 uCamUp;
uniform int uSpecies[8];     // 0 fuel, 1 flame, 2 smoke
uniform int uAdditive[8];    // 1 additive, 0 opacity-blended
uniform int uRampMode[8];    // 1 temperature ramp, 0 constant colour
uniform vec3 uColor[8];
uniform float uGain[8];
uniform float uSize[8];      // billboard size, m
uniform vec3 uRamp[8];       // ramp low K, ramp high K, blue core (0/1)
uniform vec3 uLightPos;
uniform vec3 uLightColor;
uniform float uLightIntensity;
uniform float uLightRange;   // m
uniform float uVisibleStrength;  // below it a layer's sprite is not drawn (kVisibleStrength)
uniform float uAmbient;          // share of the key light that reaches fully shadowed sprites
uniform vec3 uKeyColor;          // linear RGB of the key light
uniform vec3 uSkyColor;          // linear RGB of the ambient (sky) light in the shadows
#ifdef POINT_SPRITES
uniform float uPixelsPerMetre;   // a sprite's pixels per metre of size at unit depth (m)
uniform vec2 uGuardScale;        // the frame's share of the guard-banded viewport, per axis
#else
out vec2 vUV;
#endif
out vec4 vColor;     // additive: light per unit weight * weight; blended: lit colour, opacity
out float vWeight;   // additive: optical weight (fraction * gain)
flat out int vAdditive;
flat out vec4 vRim;  // the rim's two phases per tracer: cos, sin of 2 pi seed and of 19 seed

// Blackbody-like glow: dark red, orange, yellow, white with rising temperature; an optional
// blue band at the ramp's low end where fuel is still burning. A real flame's blue is the light
// of its reaction zone (excited CH and C2 radicals), at its base where fuel meets air, and not of
// cooling gas: so the band is weighted by the fuel's share of fuel and flame (`burning`, 0..1),
// and flame that has cooled to the ramp's low end far from any fuel dims through dark red.
vec3 temperatureRamp(float T, vec3 r, float burning) {
    float span = max(r.y - r.x, 1.0);
    float t = clamp((T - r.x) / span, 0.0, 1.0);
    vec3 c;
    if (t < 0.3)       c = mix(vec3(0.45, 0.04, 0.0), vec3(1.0, 0.28, 0.03), t / 0.3);
    else if (t < 0.6)  c = mix(vec3(1.0, 0.28, 0.03), vec3(1.0, 0.58, 0.12), (t - 0.3) / 0.3);
    else if (t < 0.85) c = mix(vec3(1.0, 0.58, 0.12), vec3(1.0, 0.84, 0.42), (t - 0.6) / 0.25);
    else               c = mix(vec3(1.0, 0.84, 0.42), vec3(1.0, 0.96, 0.86), (t - 0.85) / 0.15);
    c *= clamp(1.0 - (r.x - T) / (0.25 * span), 0.0, 1.0);  // below the ramp the glow dies out
    if (r.z > 0.5) {
        float d = (T - r.x) / (0.05 * span);
        c = mix(c, vec3(0.25, 0.45, 1.0), 0.85 * exp(-d * d) * burning);
    }
    return c;
}

void main() {
    int layer = int(iLayer);
    int sp = uSpecies[layer];
    float f = clamp(sp == 0 ? iFraction.x : (sp == 1 ? iFraction.y : iFraction.z), 0.0, 1.0);
    // Fuel's share of the burning species: 1 where only fuel is, 0 where the fuel is spent. A
    // third of the mixture as fuel already shows the whole band (the campfire's base holds
    // 0.1-0.4 of each).
    float fuelFlame = max(iFraction.x, 0.0) + max(iFraction.y, 0.0);
    float burning = fuelFlame > 0.0 ? smoothstep(0.0, 0.3, max(iFraction.x, 0.0) / fuelFlame) : 0.0;
    vec3 base = uRampMode[layer] == 1 ? temperatureRamp(iTempSeed.x, uRamp[layer], burning) : uColor[layer];
    float strength;
    vWeight = 0.0;
    if (uAdditive[layer] == 1) {
        vWeight = max(f * uGain[layer], 0.0);
        vColor = vec4(base * vWeight, 0.0);
        strength = max(vWeight * max(base.r, max(base.g, base.b)), 0.0);
    } else {
        float a = clamp(f * uGain[layer], 0.0, 1.0);
        vec3 d = uLightPos - iPosition;
        float att = uLightIntensity / (1.0 + dot(d, d) / (uLightRange * uLightRange));
        // Lit by the key light through the sprites towards it (the ambient share fills the
        // shadows; unshadowed, the colour is the layer's own) and by the fire.
        vec3 key = uAmbient * uSkyColor + (1.0 - uAmbient) * clamp(iKeyLight, 0.0, 1.0) * uKeyColor;
        vColor = vec4(base * (key + 0.6 * att * uLightColor), a);
        strength = a;
    }
    vAdditive = uAdditive[layer];
    float seed = iTempSeed.y;
    vRim = vec4(cos(6.2831853 * seed), sin(6.2831853 * seed), cos(19.0 * seed), sin(19.0 * seed));
    if (strength < uVisibleStrength) {  // invisible in this layer: collapse outside the clip volume
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        return;
    }
    float size = uSize[layer] * (0.85 + 0.3 * fract(seed * 7.31));
#ifdef POINT_SPRITES
    vec4 c = uViewProj * vec4(iPosition, 1.0);
    gl_PointSize = size * uPixelsPerMetre / max(c.w, 1e-6);
    gl_Position = vec4(c.xy * uGuardScale, c.zw);
#else
    vUV = aCorner;
    vec3 world = iPosition + (uCamRight * aCorner.x + uCamUp * aCorner.y) * (0.5 * size);
    gl_Position = uViewProj * vec4(world, 1.0);
#endif
}
)";

const char* const kParticleFragment = R"(#version 330 core
#ifndef POINT_SPRITES
in vec2 vUV;
#endif
in vec4 vColor;
in float vWeight;
flat in int vAdditive;
flat in vec4 vRim;
layout(location = 0) out vec4 oScene;
layout(location = 1) out vec4 oFlame;
layout(location = 2) out vec4 oWeight;

void main() {
#ifdef POINT_SPRITES
    vec2 vUV = vec2(2.0 * gl_PointCoord.x - 1.0, 1.0 - 2.0 * gl_PointCoord.y);  // y up, as the camera's
#endif
    float r2 = dot(vUV, vUV);
    if (r2 >= 1.0) discard;
    // Soft round sprite, (1 - r^2)^2, with a ragged rim that varies per tracer; flat at the centre:
    // n = (sin(3 t + p) + sin(5 t + q)) / 2 at the angle t of the point, with the tracer's phases
    // p = 2 pi seed and q = 19 seed. sin 3t, cos 3t, sin 5t and cos 5t come from the point's
    // direction (cos t, sin t) by the multiple-angle polynomials, with no atan or sin here.
    float n = 0.0;
    if (r2 > 1e-6) {
        vec2 u = vUV * inversesqrt(r2);  // (cos t, sin t)
        float c2 = u.x * u.x, s2 = u.y * u.y;
        float c3 = u.x * (4.0 * c2 - 3.0), s3 = u.y * (3.0 - 4.0 * s2);
        float c5 = u.x * (16.0 * c2 * c2 - 20.0 * c2 + 5.0), s5 = u.y * (16.0 * s2 * s2 - 20.0 * s2 + 5.0);
        n = 0.5 * (s3 * vRim.x + c3 * vRim.y) + 0.5 * (s5 * vRim.z + c5 * vRim.w);
    }
    float m = (1.0 - r2) * (1.0 - r2) * max(0.0, 1.0 + 0.35 * n * r2);
    if (vAdditive == 1) {
        oScene = vec4(0.0);
        oFlame = vec4(vColor.rgb * m, 0.0);
        oWeight = vec4(vWeight * m, 0.0, 0.0, 0.0);
    } else {
        float a = vColor.a * m;
        oScene = vec4(vColor.rgb * a, a);
        oFlame = vec4(0.0, 0.0, 0.0, a);
        oWeight = vec4(0.0, 0.0, 0.0, a);
    }
}
)";

const char* const kPointSpritesDefine = "#define POINT_SPRITES 1\n";

const char* const kResolveVertex = R"(#version 330 core
// One triangle that covers the viewport (no vertex buffer: gl_VertexID 0, 1, 2).
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
)";

const char* const kResolveFragment = R"(#version 330 core
uniform sampler2D uScene;
uniform sampler2D uFlame;
uniform sampler2D uWeight;
uniform sampler2D uOpaque;  // the ground and bodies at the output's size, when uSplit is 1
uniform int uSplit;         // 1: uScene holds only the particles (transmittance in alpha), over uOpaque
uniform int uTransparent;   // 1: write coverage (sprite sheets); 0: opaque
uniform float uKnee;        // optical weight up to which flame light adds linearly
uniform float uCeiling;     // what the toned weight tends to for an infinitely thick flame
uniform vec2 uOutSize;      // pixels of the destination; the targets may be smaller (preview scale)
out vec4 fragColor;

// Linear up to the knee, then a rational shoulder with slope 1 at the knee that approaches the
// ceiling: g(W) = k + (W - k) / (1 + (W - k) / (G - k)).
float shoulder(float w) {
    if (w <= uKnee) return w;
    float x = w - uKnee;
    return uKnee + x / (1.0 + x / (uCeiling - uKnee));
}

void main() {
    // Output pixel centres: texel centres of a target of the same size (exact texels), and
    // bilinear between the texels of a smaller one.
    vec2 uv = gl_FragCoord.xy / uOutSize;
    vec4 scene = texture(uScene, uv);
    // The particles' premultiplied layer "over" the opaque scene, as drawing them onto it would
    // have composited them.
    if (uSplit == 1) scene.rgb += texelFetch(uOpaque, ivec2(gl_FragCoord.xy), 0).rgb * clamp(scene.a, 0.0, 1.0);
    vec3 a = max(texture(uFlame, uv).rgb, vec3(0.0));
    float w = max(texture(uWeight, uv).r, 0.0);
    vec3 light = w > uKnee ? a * (shoulder(w) / w) : a;
    light = min(light, vec3(1.0));
    if (uTransparent == 1) {
        // Coverage: the blended layers' (1 - transmittance) combined with the flame's glow,
        // whose coverage is its brightest channel; colours stay premultiplied (rgb <= alpha).
        float glow = max(light.r, max(light.g, light.b));
        float alpha = clamp(1.0 - (1.0 - glow) * clamp(scene.a, 0.0, 1.0), 0.0, 1.0);
        fragColor = vec4(min(scene.rgb + light, vec3(alpha)), alpha);
    } else {
        fragColor = vec4(min(scene.rgb + light, vec3(1.0)), 1.0);
    }
}
)";

const char* const kSphereVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;      // unit sphere
layout(location = 1) in vec4 iCenterRadius;  // m
layout(location = 2) in float iTemperature;  // K
uniform mat4 uViewProj;
out vec3 vWorld;
out vec3 vNormal;
out float vTemperature;
void main() {
    vNormal = aPosition;
    vWorld = iCenterRadius.xyz + aPosition * iCenterRadius.w;
    vTemperature = iTemperature;
    gl_Position = uViewProj * vec4(vWorld, 1.0);
}
)";

const char* const kSphereFragment = R"(#version 330 core
in vec3 vWorld;
in vec3 vNormal;
in float vTemperature;
uniform vec3 uEye;
uniform vec3 uKeyDir;   // unit, towards the key light (the Output node's)
uniform vec3 uKeyColor; // its linear RGB
uniform vec3 uSkyColor; // the sky's, tinting the ambient light
uniform vec3 uLightPos;
uniform vec3 uLightColor;
uniform float uLightIntensity;
uniform float uLightRange;
out vec4 fragColor;
void main() {
    vec3 n = normalize(vNormal);
    vec3 albedo = vec3(0.72, 0.70, 0.68);
    vec3 ambient = mix(vec3(0.05, 0.045, 0.04), vec3(0.15, 0.16, 0.19), 0.5 + 0.5 * n.y);
    ambient *= uSkyColor;
    vec3 key = vec3(0.22) * uKeyColor * max(dot(n, uKeyDir), 0.0);
    vec3 d = uLightPos - vWorld;
    float dist2 = dot(d, d);
    vec3 l = d * inversesqrt(max(dist2, 1e-8));
    float att = uLightIntensity / (1.0 + dist2 / (uLightRange * uLightRange));
    vec3 v = normalize(uEye - vWorld);
    vec3 h = normalize(l + v);
    vec3 fire = uLightColor * att * (4.0 * max(dot(n, l), 0.0));
    vec3 spec = uLightColor * att * 0.35 * pow(max(dot(n, h), 0.0), 32.0);
    vec3 glow = vec3(1.0, 0.3, 0.05) * clamp((vTemperature - 800.0) / 1500.0, 0.0, 1.0);
    fragColor = vec4(albedo * (ambient + key + fire) + spec + glow, 1.0);
}
)";

const char* const kGroundVertex = R"(#version 330 core
layout(location = 0) in vec2 aCorner;  // [-1,1]^2
uniform mat4 uViewProj;
uniform vec3 uCenter;      // m, on the ground
uniform float uHalfSize;   // m
out vec3 vWorld;
void main() {
    vWorld = uCenter + vec3(aCorner.x, 0.0, aCorner.y) * uHalfSize;
    gl_Position = uViewProj * vec4(vWorld, 1.0);
}
)";

const char* const kGroundFragment = R"(#version 330 core
in vec3 vWorld;
uniform vec3 uCenter;
uniform float uHalfSize;
uniform float uSpacing;    // m between minor lines; every 4th is a major line
uniform vec3 uLightPos;
uniform vec3 uLightColor;
uniform float uLightIntensity;
uniform float uLightRange;
out vec4 fragColor;

float gridLine(vec2 p, float spacing) {
    vec2 c = p / spacing;
    vec2 g = abs(fract(c - 0.5) - 0.5) / max(fwidth(c), vec2(1e-6));
    return 1.0 - min(min(g.x, g.y), 1.0);
}

void main() {
    vec2 p = vWorld.xz;
    float minor = gridLine(p, uSpacing);
    float major = gridLine(p, uSpacing * 4.0);
    vec3 base = vec3(0.085, 0.085, 0.09);
    vec3 c = mix(base, vec3(0.2, 0.2, 0.22), minor * 0.6);
    c = mix(c, vec3(0.34, 0.34, 0.37), major * 0.8);
    vec3 d = uLightPos - vWorld;
    float dist2 = dot(d, d);
    float att = uLightIntensity / (1.0 + dist2 / (uLightRange * uLightRange));
    float lambert = max(d.y, 0.0) * inversesqrt(max(dist2, 1e-8));
    c *= vec3(0.75) + 6.0 * att * lambert * uLightColor;
    float r = length(vWorld.xz - uCenter.xz) / uHalfSize;
    fragColor = vec4(c * (1.0 - smoothstep(0.6, 1.0, r)), 1.0);
}
)";

const char* const kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aColor;
uniform mat4 uViewProj;
out vec3 vColor;
void main() {
    vColor = aColor;
    gl_Position = uViewProj * vec4(aPosition, 1.0);
}
)";

const char* const kLineFragment = R"(#version 330 core
in vec3 vColor;
out vec4 fragColor;
void main() { fragColor = vec4(vColor, 1.0); }
)";

const char* const kPointVertex = R"(#version 330 core
layout(location = 0) in vec4 aPositionOmega;  // m, |omega| 1/s
uniform mat4 uViewProj;
uniform float uMaxOmega;
uniform float uPointSize;  // px
out vec3 vColor;
vec3 heat(float t) {
    t = clamp(t, 0.0, 1.0) * 4.0;
    if (t < 1.0) return mix(vec3(0.1, 0.2, 1.0), vec3(0.0, 0.9, 1.0), t);
    if (t < 2.0) return mix(vec3(0.0, 0.9, 1.0), vec3(0.1, 1.0, 0.2), t - 1.0);
    if (t < 3.0) return mix(vec3(0.1, 1.0, 0.2), vec3(1.0, 0.95, 0.1), t - 2.0);
    return mix(vec3(1.0, 0.95, 0.1), vec3(1.0, 0.15, 0.05), t - 3.0);
}
void main() {
    vColor = heat(aPositionOmega.w / max(uMaxOmega, 1e-6));
    gl_PointSize = uPointSize;
    gl_Position = uViewProj * vec4(aPositionOmega.xyz, 1.0);
}
)";

const char* const kPointFragment = R"(#version 330 core
in vec3 vColor;
out vec4 fragColor;
void main() {
    vec2 q = gl_PointCoord * 2.0 - 1.0;
    if (dot(q, q) > 1.0) discard;
    fragColor = vec4(vColor, 1.0);
}
)";

}  // namespace pyro::app::shaders
