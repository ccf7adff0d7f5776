# mock3d::warnings: the warning set every mock3d target compiles with.
add_library(mock3d_warnings INTERFACE)
add_library(mock3d::warnings ALIAS mock3d_warnings)
target_compile_options(mock3d_warnings INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough>
  $<$<AND:$<BOOL:${MOCK3D_WERROR}>,$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>>:-Werror>)
