# Benchmarks (not tests): accuracy against time, written into docs/. `make bench` runs them all.
# Each bench_<area>.cpp becomes mock3d-bench-<area> and rewrites its own section of
# docs/performance.md (between <!-- BEGIN area --> and <!-- END area -->), see bench_support.h.
file(GLOB MOCK3D_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_library(mock3d_bench_support STATIC bench_support/bench_support.cpp bench_support/bench_scenes.cpp)
target_include_directories(mock3d_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bench_support)
target_link_libraries(mock3d_bench_support PUBLIC mock3d::core PRIVATE mock3d::data mock3d::warnings)
foreach(src IN LISTS MOCK3D_BENCH_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  string(REPLACE "bench_" "" area ${stem})
  # The studio's bench drives the window with the tests' X harness: it needs both.
  if(area STREQUAL "studio" AND NOT (TARGET mock3d_x_harness AND MOCK3D_BUILD_STUDIO))
    continue()
  endif()
  add_executable(mock3d-bench-${area} ${src})
  target_link_libraries(mock3d-bench-${area} PRIVATE mock3d_bench_support mock3d::core mock3d::modeling mock3d::capture mock3d::render
                                                      mock3d::data mock3d::warnings)
  set_target_properties(mock3d-bench-${area} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endforeach()
target_link_libraries(mock3d-bench-fidelity PRIVATE mock3d_fidelity)
target_compile_definitions(mock3d-bench-fidelity PRIVATE MOCK3D_MESH_DIR="${PROJECT_SOURCE_DIR}/data/meshes")
if(TARGET mock3d-bench-studio)
  target_link_libraries(mock3d-bench-studio PRIVATE mock3d_x_harness)
  target_compile_definitions(mock3d-bench-studio PRIVATE MOCK3D_CLI="$<TARGET_FILE:mock3d>")
  add_dependencies(mock3d-bench-studio mock3d)
endif()
# The pipeline bench times the layered-file commands as an artist runs them: through the program.
target_compile_definitions(mock3d-bench-pipeline PRIVATE MOCK3D_CLI="$<TARGET_FILE:mock3d>")
add_dependencies(mock3d-bench-pipeline mock3d)
