find_package(GTest REQUIRED)
include(GoogleTest)
# tests/ mirrors the module folders: tests/<module>/<unit>_test.cc.
lookout_tests(NAME common   DIR ${CMAKE_CURRENT_SOURCE_DIR}/common   DEPS lookout::common)
lookout_tests(NAME hogcore  DIR ${CMAKE_CURRENT_SOURCE_DIR}/hogcore  DEPS lookout::hogcore ${OpenCV_LIBS})
lookout_tests(NAME cascade  DIR ${CMAKE_CURRENT_SOURCE_DIR}/cascade  DEPS lookout::cascade)
lookout_tests(NAME scoring  DIR ${CMAKE_CURRENT_SOURCE_DIR}/cascade/scoring  DEPS lookout::scoring lookout::datasets)
lookout_tests(NAME datasets DIR ${CMAKE_CURRENT_SOURCE_DIR}/datasets DEPS lookout::datasets)
lookout_tests(NAME train    DIR ${CMAKE_CURRENT_SOURCE_DIR}/train    DEPS lookout::train)
lookout_tests(NAME grid     DIR ${CMAKE_CURRENT_SOURCE_DIR}/detect/grid     DEPS lookout::grid lookout::datasets)
lookout_tests(NAME vision   DIR ${CMAKE_CURRENT_SOURCE_DIR}/detect/vision   DEPS lookout::vision lookout::datasets)
lookout_tests(NAME devices  DIR ${CMAKE_CURRENT_SOURCE_DIR}/detect/devices  DEPS lookout::devices lookout::emulation)
lookout_tests(NAME emulation DIR ${CMAKE_CURRENT_SOURCE_DIR}/detect/devices/emulation
  DEPS lookout::emulation lookout::devices)
lookout_tests(NAME pointing DIR ${CMAKE_CURRENT_SOURCE_DIR}/detect/pointing DEPS lookout::pointing
  lookout::emulation lookout::devices)
lookout_tests(NAME tools    DIR ${CMAKE_CURRENT_SOURCE_DIR}/tools    DEPS lookout::common lookout::hogcore
  lookout::devices ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
lookout_tests(NAME run      DIR ${CMAKE_CURRENT_SOURCE_DIR}/tools/run DEPS lookout::run lookout::emulation
  lookout::datasets)
# lookout_node on a ROS master (skips in one line when the node was not built).
lookout_tests(NAME ros      DIR ${CMAKE_CURRENT_SOURCE_DIR}/ros      DEPS lookout::datasets lookout::common
  nlohmann_json::nlohmann_json)
if(LOOKOUT_ROS_NODE)
  target_compile_definitions(ros_tests PRIVATE LOOKOUT_NODE_BINARY="$<TARGET_FILE:lookout_node>")
  add_dependencies(ros_tests lookout_node)
else()
  target_compile_definitions(ros_tests PRIVATE LOOKOUT_NODE_BINARY="")
endif()

# The layer check fails on a forbidden include, naming file and line.
add_test(NAME CheckLayersTest.ForbiddenIncludeFailsNamingFileAndLine
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers_test.sh ${PROJECT_SOURCE_DIR})

# The installed package works for another project (built with this build's compiler and,
# in a sanitizer build, its sanitizer runtime, which the instrumented libraries need).
set(_consumer_args -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
if(LOOKOUT_SANITIZE OR LOOKOUT_FUZZ)
  list(APPEND _consumer_args "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined")
endif()
add_test(NAME InstallTest.FindPackageAndLinkHogcore
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh
                 ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${_consumer_args})
set_tests_properties(InstallTest.FindPackageAndLinkHogcore PROPERTIES TIMEOUT 600)
