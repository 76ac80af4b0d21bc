lookout_module(NAME common DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
