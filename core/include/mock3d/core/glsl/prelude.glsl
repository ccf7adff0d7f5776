// GLSL side of the shared-math prelude. Stage shaders include this first; the C++ side of the
// same definitions is mock3d/core/glsl_math.h. Shared files (everything else in this folder) are
// written in the common subset of GLSL 3.30 and C++17 + GLM:
//   - `real` for scalars (float on the GPU, double in the CPU reference),
//   - vec2/vec3/vec4 and GLSL built-ins (dot, length, clamp, mix, floor, ...),
//   - INOUT(T) / OUT(T) for reference parameters, no arrays, no samplers, no `f` suffixes.
#define real float
#define INOUT(T) inout T
#define OUT(T) out T

// The index of x's lowest set bit (x > 0): the exponent of x & -x, a power of two that a float
// holds exactly (GLSL 3.30 has no findLSB). The C++ side is in glsl_math.h.
int lowest_set_bit(int x) { return ((floatBitsToInt(float(x & -x)) >> 23) & 255) - 127; }

// True when x is neither NaN nor infinite. The C++ side is in glsl_math.h.
bool is_finite(float x) { return !isnan(x) && !isinf(x); }
