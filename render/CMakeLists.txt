# mock3d_render: the OpenGL 3.3 core renderer, its contexts (EGL headless, GLFW windowed) and the
# embedded, build-time-validated shaders. Depends on core only.
add_library(mock3d_render
  src/gl.cpp
  src/program.cpp
  src/texture.cpp
  src/shader_source.cpp
  src/egl_context.cpp
  src/glfw_context.cpp
  src/plan.cpp
  src/light_lines.cpp
  src/line_sweep.cpp
  src/reference.cpp
  src/pass_context.cpp
  src/pass_decode.cpp
  src/pass_ao.cpp
  src/ao_fft.cpp
  src/pass_shadow.cpp
  src/pass_cast.cpp
  src/pass_shade.cpp
  src/pass_composite.cpp
  src/rect_batch.cpp
  src/depth_order.cpp
  src/renderer.cpp
  src/bake.cpp)
add_library(mock3d::render ALIAS mock3d_render)
target_include_directories(mock3d_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mock3d_render
  PUBLIC mock3d::core
  PRIVATE PkgConfig::EPOXY glfw ${MOCK3D_FFTWF} ${MOCK3D_FFTWF_THREADS} mock3d::warnings mock3d::sanitizers)
mock3d_embed_shaders(mock3d_render
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/shaders ${PROJECT_SOURCE_DIR}/core/include
  STAGES fullscreen.vert rects.vert decode.frag ao.frag ao_heights.frag shadow.frag shadow_lines_interp.frag shadow_lines_exact.frag lines_sample.frag lines_scan.frag lines_shell.frag lines_pyramid.frag lines_march.frag shade.frag composite.frag cover_tiles.frag blit.frag cast_march.frag cast_combine.frag cast_lifts.frag layer_depth.frag
         bake.vert bake_front.frag bake_peel.frag bake_resolve.frag)
