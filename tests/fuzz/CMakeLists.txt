# The fuzz harnesses (docs/reliability.md), one executable per reader: mock3d-fuzz-<name>.
#  - With MOCK3D_FUZZ (clang, `make fuzz`): linked with libFuzzer, every mock3d source built with
#    -fsanitize=fuzzer-no-link,address,undefined (cmake/Sanitizers.cmake).
#  - Otherwise: linked with replay_main.cpp, which runs each input once; CTest replays the seed
#    corpora and the regression inputs through them (`make test`, and sanitized in `make test-asan`).
set(MOCK3D_FUZZ_HARNESSES scene image mesh light_path sketch svg ora psd capture)
set(MOCK3D_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_custom_target(mock3d-fuzzers)
foreach(name IN LISTS MOCK3D_FUZZ_HARNESSES)
  set(target mock3d-fuzz-${name})
  if(MOCK3D_FUZZ)
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE MOCK3D_FUZZ_ASSETS="${MOCK3D_FUZZ_DIR}/assets")
  target_link_libraries(${target} PRIVATE mock3d::core mock3d::warnings mock3d::sanitizers)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(mock3d-fuzzers ${target})
endforeach()
target_link_libraries(mock3d-fuzz-mesh PRIVATE mock3d::modeling)
target_link_libraries(mock3d-fuzz-sketch PRIVATE mock3d::modeling)
target_link_libraries(mock3d-fuzz-svg PRIVATE mock3d::modeling)
target_link_libraries(mock3d-fuzz-capture PRIVATE mock3d::capture)

if(NOT MOCK3D_FUZZ)
  # The seed corpora's generator (its output is committed under tests/fuzz).
  add_executable(mock3d-fuzz-seeds make_seeds.cpp)
  target_include_directories(mock3d-fuzz-seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # support/mesh_files.h
  target_link_libraries(mock3d-fuzz-seeds PRIVATE mock3d::core mock3d::data mock3d::warnings)
  set_target_properties(mock3d-fuzz-seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  # The smoke run: every seed and every regression input through its harness once.
  foreach(name IN LISTS MOCK3D_FUZZ_HARNESSES)
    set(inputs ${MOCK3D_FUZZ_DIR}/corpus/${name})
    if(EXISTS ${MOCK3D_FUZZ_DIR}/regressions/${name})
      list(APPEND inputs ${MOCK3D_FUZZ_DIR}/regressions/${name})
    endif()
    add_test(NAME Fuzz.replay.${name} COMMAND mock3d-fuzz-${name} ${inputs})
    set_tests_properties(Fuzz.replay.${name} PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive;MOCK3D_THREADS=1" TIMEOUT 600)
  endforeach()
endif()
