lookout_module(NAME cascade DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::hogcore lookout::common nlohmann_json::nlohmann_json)
