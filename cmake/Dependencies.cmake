# Every external dependency, found once, each with a fix-it message naming the Debian package.
# `scripts/install-deps.sh` installs all of them.
function(mock3d_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "mock3d: ${what} not found. Try: sudo apt-get install ${package}  "
                        "(or run scripts/install-deps.sh, which installs everything mock3d needs)")
  endif()
endfunction()

find_package(PkgConfig QUIET)
mock3d_require(PKG_CONFIG_FOUND "pkg-config" "pkg-config")

find_package(Eigen3 3.3 QUIET NO_MODULE)
mock3d_require(Eigen3_FOUND "Eigen 3" "libeigen3-dev")

find_package(OpenCV QUIET COMPONENTS core imgproc)
mock3d_require(OpenCV_FOUND "OpenCV (core, imgproc)" "libopencv-dev")

find_package(OpenImageIO QUIET CONFIG)
mock3d_require(OpenImageIO_FOUND "OpenImageIO" "libopenimageio-dev")

find_package(Ceres QUIET)
mock3d_require(Ceres_FOUND "Ceres Solver" "libceres-dev")

find_package(nlohmann_json 3 QUIET)
mock3d_require(nlohmann_json_FOUND "nlohmann-json" "nlohmann-json3-dev")

find_package(CLI11 QUIET CONFIG)
mock3d_require(CLI11_FOUND "CLI11" "libcli11-dev")

find_package(glm QUIET CONFIG)
mock3d_require(glm_FOUND "GLM" "libglm-dev")

pkg_check_modules(EPOXY QUIET IMPORTED_TARGET epoxy)
mock3d_require(EPOXY_FOUND "libepoxy (OpenGL/EGL dispatch)" "libepoxy-dev")

find_package(glfw3 3.3 QUIET)
mock3d_require(glfw3_FOUND "GLFW 3" "libglfw3-dev")

pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
mock3d_require(IMGUI_FOUND "Dear ImGui" "libimgui-dev")

pkg_check_modules(FFTW QUIET IMPORTED_TARGET fftw3)
mock3d_require(FFTW_FOUND "FFTW 3" "libfftw3-dev")
find_library(MOCK3D_FFTW_THREADS fftw3_threads HINTS ${FFTW_LIBRARY_DIRS})
mock3d_require(MOCK3D_FFTW_THREADS "FFTW 3's threads library (fftw3_threads)" "libfftw3-dev")
# Single precision (the renderer's ambient occlusion by FFT), in the same package.
find_library(MOCK3D_FFTWF fftw3f HINTS ${FFTW_LIBRARY_DIRS})
find_library(MOCK3D_FFTWF_THREADS fftw3f_threads HINTS ${FFTW_LIBRARY_DIRS})
mock3d_require(MOCK3D_FFTWF "FFTW 3 in single precision (fftw3f)" "libfftw3-dev")
mock3d_require(MOCK3D_FFTWF_THREADS "FFTW 3's single-precision threads library (fftw3f_threads)" "libfftw3-dev")

find_package(assimp 5 QUIET CONFIG)
mock3d_require(assimp_FOUND "assimp (mesh import for baking)" "libassimp-dev")

find_package(pugixml QUIET CONFIG)
mock3d_require(pugixml_FOUND "pugixml (SVG drawings for sketching)" "libpugixml-dev")

# Through pkg-config: Debian 12's libzip CMake package names tools (zipcmp) that libzip-dev does
# not install, which fails the configure.
pkg_check_modules(LIBZIP QUIET IMPORTED_TARGET libzip)
mock3d_require(LIBZIP_FOUND "libzip (OpenRaster layered files)" "libzip-dev")

find_program(MOCK3D_GLSLANG glslangValidator)
mock3d_require(MOCK3D_GLSLANG "glslangValidator (build-time shader validation)" "glslang-tools")

find_package(Threads REQUIRED)
