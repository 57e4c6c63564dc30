// GLSL 3.30 core sources of the viewport, as raw string literals (see shaders.cpp).
#pragma once

namespace pyro::app::shaders {

// Tracer sprites: every render layer of every tracer in one draw, into the three
// floating-point targets described in shaders.cpp; as points with kPointSpritesDefine after the
// #version line, as instanced triangles without.
extern const char* const kParticleVertex;
extern const char* const kParticleFragment;
extern const char* const kPointSpritesDefine;
// Resolve: scene + toned flame light into the destination framebuffer.
extern const char* const kResolveVertex;
extern const char* const kResolveFragment;
// Shaded spheres (bodies), lit by the fire light.
extern const char* const kSphereVertex;
extern const char* const kSphereFragment;
// Ground plane with a procedural grid, lit by the fire light.
extern const char* const kGroundVertex;
extern const char* const kGroundFragment;
// Debug views: coloured lines (velocity slice) and vorton points.
extern const char* const kLineVertex;
extern const char* const kLineFragment;
extern const char* const kPointVertex;
extern const char* const kPointFragment;

}  // namespace pyro::app::shaders
