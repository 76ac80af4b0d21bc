# detect/ is three libraries: grid (laser occupancy grid, moving objects; depends on
# nothing above it), vision (sliding-window detector) and pointing (geometry, PTU, fusion).
lookout_module(NAME grid DIR ${CMAKE_CURRENT_SOURCE_DIR}/grid
  DEPS lookout::common Eigen3::Eigen ${OpenCV_LIBS})
lookout_module(NAME vision DIR ${CMAKE_CURRENT_SOURCE_DIR}/vision
  DEPS lookout::scoring lookout::cascade lookout::hogcore lookout::common ${OpenCV_LIBS} TBB::tbb)
lookout_module(NAME pointing DIR ${CMAKE_CURRENT_SOURCE_DIR}/pointing
  DEPS lookout::grid lookout::vision lookout::scoring lookout::datasets lookout::common Eigen3::Eigen Threads::Threads
  ${OpenCV_LIBS} yaml-cpp nlohmann_json::nlohmann_json)
add_library(lookout_detect INTERFACE)
add_library(lookout::detect ALIAS lookout_detect)
set_target_properties(lookout_detect PROPERTIES EXPORT_NAME detect)
target_link_libraries(lookout_detect INTERFACE lookout::grid lookout::vision lookout::pointing)
install(TARGETS lookout_detect EXPORT lookoutTargets)
