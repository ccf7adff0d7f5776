# mock3d::sanitizers: ASan + UBSan when MOCK3D_SANITIZE is on (`make test-asan`); with MOCK3D_FUZZ
# (`make fuzz`) also libFuzzer's coverage instrumentation, so every mock3d source guides the fuzzer.
add_library(mock3d_sanitizers INTERFACE)
add_library(mock3d::sanitizers ALIAS mock3d_sanitizers)
if(MOCK3D_SANITIZE)
  target_compile_options(mock3d_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(mock3d_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(MOCK3D_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOCK3D_FUZZ needs clang's libFuzzer, but the C++ compiler is ${CMAKE_CXX_COMPILER_ID}: "
                        "configure a separate build folder with CC=clang CXX=clang++ (`make fuzz` does), and install "
                        "clang and libclang-rt-dev where they are missing (scripts/install-deps.sh --fuzz)")
  endif()
  target_compile_options(mock3d_sanitizers INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  target_link_options(mock3d_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
