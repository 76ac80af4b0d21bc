lookout_module(NAME hogcore DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::common opencv_core opencv_imgproc)
