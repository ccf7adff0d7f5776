# mock3d_capture: photographs to shape maps (OpenCV for segmentation, Ceres for calibration).
# Depends on core and modeling.
file(GLOB MOCK3D_CAPTURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mock3d_capture ${MOCK3D_CAPTURE_SOURCES})
add_library(mock3d::capture ALIAS mock3d_capture)
target_include_directories(mock3d_capture PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mock3d_capture
  PUBLIC mock3d::core mock3d::modeling
  PRIVATE ${OpenCV_LIBS} Ceres::ceres mock3d::warnings mock3d::sanitizers)
target_include_directories(mock3d_capture PRIVATE ${OpenCV_INCLUDE_DIRS})
