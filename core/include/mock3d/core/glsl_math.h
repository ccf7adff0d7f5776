#pragma once
// C++ side of the math shared with the GPU shaders (STYLE.md item 6: one source, two targets).
// The .glsl files under mock3d/core/glsl/ are compiled here as C++ with GLM standing in for the
// GLSL built-ins, in double precision, inside mock3d::glsl. The GPU compiles the very same text
// in float. Tests compare the two; the CPU reference renderer calls these functions.
#include <cmath>
#include <glm/glm.hpp>

namespace mock3d::glsl {
using namespace glm;
using real = double;
using vec2 = glm::dvec2;
using vec3 = glm::dvec3;
using vec4 = glm::dvec4;
using mat4 = glm::dmat4;
using ivec2 = glm::ivec2;
using std::sqrt;
using glm::max;
using glm::min;
#define INOUT(T) T&
#define OUT(T) T&
/// The index of x's lowest set bit (x > 0); the GLSL side is in prelude.glsl.
inline int lowest_set_bit(int x) { return __builtin_ctz(unsigned(x)); }
/// True when x is neither NaN nor infinite; the GLSL side is in prelude.glsl.
inline bool is_finite(double x) { return std::isfinite(x); }
// Internal linkage: every translation unit gets its own copy (GLSL has no `inline`).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
namespace {
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
#include "mock3d/core/glsl/bake.glsl"
#include "mock3d/core/glsl/line_grid.glsl"
}  // namespace
#pragma GCC diagnostic pop
#undef INOUT
#undef OUT
}  // namespace mock3d::glsl
