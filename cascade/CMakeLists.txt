lookout_module(NAME cascade DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::hogcore lookout::common nlohmann_json::nlohmann_json)
# cascade/scoring: how a window gets a score (the WindowScorer interface, the cascade and
# linear scorers, the factory that loads them), next to the models it scores with.
lookout_module(NAME scoring DIR ${CMAKE_CURRENT_SOURCE_DIR}/scoring
  DEPS lookout::cascade lookout::hogcore lookout::common ${OpenCV_LIBS})
# The AVX-512 copy of the batch kernel: see hogcore/CMakeLists.txt.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(cascade_evaluator.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
