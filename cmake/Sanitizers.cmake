# mock3d::sanitizers: ASan + UBSan when MOCK3D_SANITIZE is on (`make test-asan`).
add_library(mock3d_sanitizers INTERFACE)
add_library(mock3d::sanitizers ALIAS mock3d_sanitizers)
if(MOCK3D_SANITIZE)
  target_compile_options(mock3d_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(mock3d_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
