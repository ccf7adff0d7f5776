# The `mock3d` program (CLI) and, later, the studio. Depends on every module; nothing depends on it.
include(${CMAKE_CURRENT_SOURCE_DIR}/studio/studio_core.cmake)
file(GLOB MOCK3D_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(mock3d ${MOCK3D_CLI_SOURCES})
target_link_libraries(mock3d PRIVATE mock3d::core mock3d::modeling mock3d::capture mock3d::render mock3d::data mock3d_studio_core
                                     CLI11::CLI11 nlohmann_json::nlohmann_json mock3d::warnings mock3d::sanitizers)
set_target_properties(mock3d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
