# mock3d_modeling: sketching shape maps, Poisson integration and curl diagnostics (no OpenGL).
# Depends on core. Eigen (sparse solvers), FFTW (DCT Poisson), Ceres (fitting), nlohmann-json
# (reports and sketch files), assimp (mesh import for baking), OpenCV (regions of raster line
# drawings, distance transforms) and pugixml (SVG drawings).
file(GLOB MOCK3D_MODELING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mock3d_modeling ${MOCK3D_MODELING_SOURCES})
add_library(mock3d::modeling ALIAS mock3d_modeling)
target_include_directories(mock3d_modeling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mock3d_modeling
  PUBLIC mock3d::core
  PRIVATE Eigen3::Eigen ${MOCK3D_FFTW_THREADS} PkgConfig::FFTW Ceres::ceres nlohmann_json::nlohmann_json assimp::assimp ${OpenCV_LIBS}
          pugixml::pugixml mock3d::warnings mock3d::sanitizers)
target_include_directories(mock3d_modeling PRIVATE ${OpenCV_INCLUDE_DIRS})
