lookout_module(NAME datasets DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::scoring lookout::hogcore lookout::common ${OpenCV_LIBS} Boost::iostreams ${LZ4_LIBRARY} TBB::tbb Eigen3::Eigen)
