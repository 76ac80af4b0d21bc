# One program, `lookout`; each subcommand is one *_command.cc file that registers itself.
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(lookout ${_srcs})
target_include_directories(lookout PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout PRIVATE
  lookout::common lookout::hogcore lookout::cascade lookout::scoring lookout::datasets lookout::train
  lookout::detect Boost::program_options ${OpenCV_LIBS} TBB::tbb yaml-cpp
  nlohmann_json::nlohmann_json)
install(TARGETS lookout EXPORT lookoutTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
