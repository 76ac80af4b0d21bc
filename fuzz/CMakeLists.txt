# libFuzzer targets (LOOKOUT_FUZZ=ON, clang): one per parser of outside input, each
# <name>_fuzzer.cc with its seed corpus in corpus/<name>/ (docs/RELIABILITY.md;
# scripts/fuzz.sh runs them). Built with the sanitizers of the top-level options.

# The module each target needs, where it is not lookout::datasets.
set(_fuzz_module_model_file_fuzzer cascade)
set(_fuzz_module_linear_svm_fuzzer scoring)
set(_fuzz_module_npy_fuzzer common)
set(_fuzz_module_checkpoint_fuzzer train)
set(_fuzz_module_scip_fuzzer devices)
set(_fuzz_module_ptu_reply_fuzzer devices)
set(_fuzz_module_robot_config_fuzzer run)
set(_fuzz_module_bundle_fuzzer run)
set(_fuzz_module_leg_model_fuzzer grid)

file(GLOB _fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzzer.cc)
foreach(_src ${_fuzzers})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
  # Each target links the lowest module that holds its parser (fewer instrumented objects
  # to build for a one-parser campaign): the table above, lookout::datasets otherwise.
  set(_deps lookout::datasets)
  if(DEFINED _fuzz_module_${_name})
    set(_deps lookout::${_fuzz_module_${_name}})
  endif()
  target_link_libraries(${_name} PRIVATE ${_deps})
endforeach()
