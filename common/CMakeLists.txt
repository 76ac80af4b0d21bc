lookout_module(NAME common DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS ${OpenCV_LIBS} Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
# common/version.h: the project version (CMakeLists.txt's project()), configured once.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in ${PROJECT_BINARY_DIR}/generated/common/version.h @ONLY)
target_include_directories(lookout_common PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
install(FILES ${PROJECT_BINARY_DIR}/generated/common/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lookout/common)
