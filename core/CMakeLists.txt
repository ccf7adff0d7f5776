# mock3d_core: images, image I/O (OpenImageIO), shape maps, the scene model and its file format.
# Depends on no other mock3d module. OpenImageIO, nlohmann-json, libzip and pugixml (layered files)
# stay PRIVATE.
add_library(mock3d_core
  src/error.cpp
  src/memory.cpp
  src/image.cpp
  src/colour.cpp
  src/image_io.cpp
  src/image_structure.cpp
  src/shape_map.cpp
  src/text_file.cpp
  src/utf8.cpp
  src/output_set.cpp
  src/json_reader.cpp
  src/light_path.cpp
  src/scene.cpp
  src/scene_file.cpp
  src/scene_assets.cpp
  src/mesh.cpp
  src/mesh_bake.cpp
  src/zip_archive.cpp
  src/openraster.cpp
  src/layered_import.cpp)
add_library(mock3d::core ALIAS mock3d_core)
target_include_directories(mock3d_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mock3d_core
  PUBLIC glm::glm Eigen3::Eigen
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json PkgConfig::LIBZIP pugixml::pugixml mock3d::warnings mock3d::sanitizers)
# image_cv.h is header-only; targets that include it link OpenCV themselves.
