# libFuzzer targets (LOOKOUT_FUZZ=ON, clang): one per parser of outside input, each
# <name>_fuzzer.cc with its seed corpus in corpus/<name>/ (docs/RELIABILITY.md;
# scripts/fuzz.sh runs them). Built with the sanitizers of the top-level options.
file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc)
foreach(_src ${_fuzzers})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  # Each target links the lowest module that holds its parser (fewer instrumented objects
  # to build for a one-parser campaign).
  set(_deps lookout::datasets)
  if(_name MATCHES "^(model_file)_fuzzer$")
    set(_deps lookout::cascade)
  elseif(_name MATCHES "^(linear_svm)_fuzzer$")
    set(_deps lookout::scoring)
  elseif(_name MATCHES "^(npy)_fuzzer$")
    set(_deps lookout::common)
  elseif(_name MATCHES "^(checkpoint)_fuzzer$")
    set(_deps lookout::train)
  elseif(_name MATCHES "^(scip|ptu_reply)_fuzzer$")
    set(_deps lookout::devices)
  elseif(_name MATCHES "^(robot_config)_fuzzer$")
    set(_deps lookout::run)
  endif()
  target_link_libraries(${_name} PRIVATE ${_deps})
endforeach()
