# The `mock3d` program: the CLI (cli/) and the studio window (studio/). Depends on every module;
# nothing depends on it. The studio's document model is a library of its own (no window), which
# the tests link too.
include(${CMAKE_CURRENT_SOURCE_DIR}/studio/studio_core.cmake)
file(GLOB MOCK3D_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mock3d ${MOCK3D_CLI_SOURCES})
target_link_libraries(mock3d PRIVATE mock3d::core mock3d::modeling mock3d::capture mock3d::render mock3d::data mock3d_studio_core
                                     CLI11::CLI11 nlohmann_json::nlohmann_json mock3d::warnings mock3d::sanitizers)
set_target_properties(mock3d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(MOCK3D_BUILD_STUDIO)
  # The window's sources, listed (document.cpp and watch.cpp are mock3d_studio_core's).
  target_sources(mock3d PRIVATE
    studio/studio_app.cpp studio/viewport.cpp studio/panels.cpp studio/inspect.cpp studio/inspect_render.cpp
    studio/sketch_tool.cpp studio/file_dialog.cpp)
  target_compile_definitions(mock3d PRIVATE MOCK3D_HAVE_STUDIO=1)
  target_link_libraries(mock3d PRIVATE PkgConfig::IMGUI glfw PkgConfig::EPOXY)
endif()
