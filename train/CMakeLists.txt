lookout_module(NAME train DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::scoring lookout::cascade lookout::hogcore lookout::datasets lookout::grid lookout::common TBB::tbb)
