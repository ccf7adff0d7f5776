// GLSL side of the shared-math prelude. Stage shaders include this first; the C++ side of the
// same definitions is mock3d/core/glsl_math.h. Shared files (everything else in this folder) are
// written in the common subset of GLSL 3.30 and C++17 + GLM:
//   - `real` for scalars (float on the GPU, double in the CPU reference),
//   - vec2/vec3/vec4 and GLSL built-ins (dot, length, clamp, mix, floor, ...),
//   - INOUT(T) / OUT(T) for reference parameters, no arrays, no samplers, no `f` suffixes.
#define real float
#define INOUT(T) inout T
#define OUT(T) out T
