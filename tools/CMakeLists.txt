# Two small libraries that only the program (and tests) link:
#  run    the wiring of `lookout run`: robot_config (config to components), robot_session,
#         grid_laser_source (simulator, log and live laser sources), simulated_camera;
#  bench  baselines that `lookout bench` compares against (bare_log_odds_grid).
lookout_module(NAME run DIR ${CMAKE_CURRENT_SOURCE_DIR}/run
  DEPS lookout::pointing lookout::grid lookout::vision lookout::devices lookout::emulation
  lookout::datasets lookout::cascade lookout::hogcore lookout::common ${OpenCV_LIBS}
  yaml-cpp nlohmann_json::nlohmann_json)
lookout_module(NAME bench DIR ${CMAKE_CURRENT_SOURCE_DIR}/bench
  DEPS lookout::grid lookout::common Eigen3::Eigen)

# One program, `lookout`; each subcommand is one *_command.cc file that registers itself.
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(lookout ${_srcs})
target_include_directories(lookout PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout PRIVATE
  lookout::common lookout::hogcore lookout::cascade lookout::scoring lookout::datasets lookout::train
  lookout::detect lookout::emulation lookout::run lookout::bench Boost::program_options
  ${OpenCV_LIBS} TBB::tbb yaml-cpp nlohmann_json::nlohmann_json)
add_dependencies(lookout check_layers)
install(TARGETS lookout EXPORT lookoutTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
