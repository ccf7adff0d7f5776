// Texel accessors that effects.glsl needs, over the decoded layer textures (clamped to the grid).
uniform sampler2D g_geo;
uniform sampler2D g_aux;
ivec2 grid_size() { return textureSize(g_aux, 0); }
vec4 texel_geo(ivec2 t) { return texelFetch(g_geo, clamp(t, ivec2(0), grid_size() - 1), 0); }
vec4 texel_aux(ivec2 t) { return texelFetch(g_aux, clamp(t, ivec2(0), grid_size() - 1), 0); }
