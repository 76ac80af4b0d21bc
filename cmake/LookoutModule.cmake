# lookout_module(NAME name DIR dir DEPS ...): one static library per module folder.
# Sources: every *.cc in DIR except *_test.cc. Headers are included from the repository
# root ("hogcore/hog_options.h"), and installed under include/lookout/ (consumers write
# <lookout/hogcore/hog_options.h>).
function(lookout_module)
  cmake_parse_arguments(M "" "NAME;DIR" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${M_DIR}/*.cc)
  list(FILTER _srcs EXCLUDE REGEX "_test\\.cc$")
  file(GLOB _hdrs CONFIGURE_DEPENDS ${M_DIR}/*.h)
  set(_t lookout_${M_NAME})
  if(_srcs)
    add_library(${_t} STATIC ${_srcs} ${_hdrs})
    set(_scope PUBLIC)
  else()
    add_library(${_t} INTERFACE)
    set(_scope INTERFACE)
  endif()
  add_library(lookout::${M_NAME} ALIAS ${_t})
  # No library builds while a module includes what its arrows forbid (check_layers.cmake).
  add_dependencies(${_t} check_layers)
  set_target_properties(${_t} PROPERTIES EXPORT_NAME ${M_NAME})
  target_include_directories(${_t} ${_scope}
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lookout>)
  target_link_libraries(${_t} ${_scope} ${M_DEPS})
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR} ${M_DIR})
  if(_hdrs)
    install(FILES ${_hdrs} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lookout/${_rel})
  endif()
  install(TARGETS ${_t} EXPORT lookoutTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# lookout_tests(NAME name DIR dir DEPS ...): one GoogleTest program per test folder,
# from every *_test.cc in it; each TEST becomes a CTest case.
function(lookout_tests)
  cmake_parse_arguments(T "" "NAME;DIR" "DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS ${T_DIR}/*_test.cc)
  if(NOT _srcs)
    return()
  endif()
  file(GLOB _support CONFIGURE_DEPENDS ${T_DIR}/*.cc)
  list(FILTER _support EXCLUDE REGEX "_test\\.cc$")
  add_executable(${T_NAME}_tests ${_srcs} ${_support} ${PROJECT_SOURCE_DIR}/tests/test_main.cc
    ${PROJECT_SOURCE_DIR}/tests/test_support.cc)
  target_include_directories(${T_NAME}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${T_NAME}_tests PRIVATE ${T_DEPS} GTest::gtest)
  target_compile_definitions(${T_NAME}_tests PRIVATE
    LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LOOKOUT_BINARY="$<TARGET_FILE:lookout>")
  add_dependencies(${T_NAME}_tests lookout)
  gtest_discover_tests(${T_NAME}_tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600)
endfunction()
