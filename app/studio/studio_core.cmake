# mock3d_studio_core: the studio's document model (undo, save, autosave) and file watcher, without
# any window, so the CLI and the tests link it too. Included from app/CMakeLists.txt.
add_library(mock3d_studio_core STATIC ${CMAKE_CURRENT_LIST_DIR}/document.cpp ${CMAKE_CURRENT_LIST_DIR}/watch.cpp)
target_include_directories(mock3d_studio_core PUBLIC ${CMAKE_CURRENT_LIST_DIR}/..)  # "studio/document.h"
# nlohmann_json stays PRIVATE: the autosave's envelope and the compact undo snapshots.
target_link_libraries(mock3d_studio_core
  PUBLIC mock3d::core
  PRIVATE nlohmann_json::nlohmann_json mock3d::warnings mock3d::sanitizers)
