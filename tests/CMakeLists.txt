# The test suite: GoogleTest through CTest, one executable per module folder, each test its own
# CTest entry (gtest_discover_tests). GL tests run headless on EGL (llvmpipe where no GPU).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(mock3d_test_support STATIC support/test_support.cpp)
target_include_directories(mock3d_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mock3d_test_support PUBLIC mock3d::core GTest::gtest mock3d::warnings mock3d::sanitizers)
target_compile_definitions(mock3d_test_support PUBLIC
  MOCK3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MOCK3D_BINARY_DIR="${PROJECT_BINARY_DIR}"
  MOCK3D_CLI="$<TARGET_FILE:mock3d>")

# mock3d_add_tests(<name> <folder> LIBS <libs...>): every tests/<folder>/*.cpp into test_<name>.
function(mock3d_add_tests name folder)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${name} ${sources})
  target_link_libraries(test_${name} PRIVATE mock3d_test_support GTest::gtest_main ${ARG_LIBS})
  add_dependencies(test_${name} mock3d)
  if(name STREQUAL "render")
    target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/render/src)  # white-box tests
    target_link_libraries(test_${name} PRIVATE PkgConfig::EPOXY)
  endif()
  if(name STREQUAL "modeling")
    target_include_directories(test_${name} PRIVATE ${PROJECT_SOURCE_DIR}/modeling/src)  # white-box tests
  endif()
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive" DISCOVERY_TIMEOUT 60)
endfunction()

find_package(ZLIB REQUIRED)  # tests/support/zip_bytes.h builds zip archives byte by byte
mock3d_add_tests(core core LIBS mock3d::data OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json ZLIB::ZLIB)
mock3d_add_tests(render render LIBS mock3d::render mock3d::data)
mock3d_add_tests(modeling modeling LIBS mock3d::modeling mock3d::data nlohmann_json::nlohmann_json)
mock3d_add_tests(capture capture LIBS mock3d::capture mock3d::data)
mock3d_add_tests(app app LIBS mock3d::data mock3d_studio_core OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json ZLIB::ZLIB)
mock3d_add_tests(bake bake LIBS mock3d::modeling mock3d::render mock3d::data)
mock3d_add_tests(fidelity fidelity LIBS mock3d_fidelity mock3d::data)
target_compile_definitions(test_fidelity PRIVATE MOCK3D_MESH_DIR="${PROJECT_SOURCE_DIR}/data/meshes")

# The studio's window tests (tests/studio): a real X11 window driven with xdotool and read back
# with xwd (x_harness.h). Each test is its own CTest entry and runs under its own Xvfb: xvfb-run is
# the executable's CROSSCOMPILING_EMULATOR, which gtest_discover_tests puts in front of the test
# listing and of every test command. Without xvfb-run the tests that need a display skip.
file(GLOB studio_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studio/*.cpp)
list(REMOVE_ITEM studio_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/studio/x_probe.cpp ${CMAKE_CURRENT_SOURCE_DIR}/studio/x_harness.cpp)
add_library(mock3d_x_harness STATIC studio/x_harness.cpp)  # also drives mock3d-bench-studio
target_include_directories(mock3d_x_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/studio)
target_link_libraries(mock3d_x_harness PUBLIC mock3d::core PRIVATE mock3d::warnings)
add_executable(studio_x_probe studio/x_probe.cpp)  # the harness's own test window (GLFW + GL)
target_link_libraries(studio_x_probe PRIVATE glfw PkgConfig::EPOXY mock3d::warnings mock3d::sanitizers)
add_executable(test_studio ${studio_test_sources})
target_link_libraries(test_studio PRIVATE mock3d_x_harness mock3d_test_support GTest::gtest_main mock3d::core)
target_compile_definitions(test_studio PRIVATE MOCK3D_STUDIO_X_PROBE="$<TARGET_FILE:studio_x_probe>")
add_dependencies(test_studio mock3d studio_x_probe)
find_program(MOCK3D_XVFB_RUN xvfb-run)
if(MOCK3D_XVFB_RUN)
  set_target_properties(test_studio PROPERTIES
    CROSSCOMPILING_EMULATOR "${MOCK3D_XVFB_RUN};-a;-s;-screen 0 1600x1000x24")
endif()
gtest_discover_tests(test_studio TEST_PREFIX "studio." WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive" TIMEOUT 120 DISCOVERY_TIMEOUT 60)
