cmake_minimum_required(VERSION 3.25)
project(lookout VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: every figure in docs/ comes from an optimised build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LOOKOUT_NATIVE "Compile for the build machine's CPU (-march=native; the binary may not run elsewhere: off by default, the kernels dispatch at run time, hogcore/simd_target.h)" OFF)
option(LOOKOUT_BUILD_TESTS "Build the GoogleTest suite" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-deprecated-enum-enum-conversion)
# GCC 12 (Debian 12's compiler) reports -Wrestrict inside libstdc++'s char_traits.h for
# `"literal" + std::string` once inlined: a false positive with impossible sizes (GCC bug
# 105329). Only there is it turned off; clang and later GCC keep the warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
# No silent fusing of a*b+c into FMA: results must not depend on where the compiler
# chose to contract (the fast HOG path is tested against the scalar reference to 1e-5,
# and models must be reproducible on other machines).
add_compile_options(-ffp-contract=off)
if(LOOKOUT_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitizers (docs/RELIABILITY.md): LOOKOUT_SANITIZE=ON builds everything, tests included,
# with AddressSanitizer + UndefinedBehaviorSanitizer (any report fails: no recovery);
# LOOKOUT_FUZZ=ON (clang only) adds the libFuzzer targets of fuzz/, instrumented too.
option(LOOKOUT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LOOKOUT_FUZZ "Build the libFuzzer targets (clang; implies the sanitizers)" OFF)
if(LOOKOUT_SANITIZE OR LOOKOUT_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(LOOKOUT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LOOKOUT_FUZZ needs clang (CXX=clang++-14); libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
include(cmake/LookoutModule.cmake)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio objdetect ml)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options iostreams)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# liblz4 (Debian liblz4-dev): the lz4 frames of compressed ROS bag chunks.
find_path(LZ4_INCLUDE_DIR lz4frame.h REQUIRED)
find_library(LZ4_LIBRARY lz4 REQUIRED)

# The layers' arrows (cmake/check_layers.cmake, docs/ARCHITECTURE.md): a module that
# includes a header its arrows do not allow fails the build, before any library compiles.
add_custom_target(check_layers ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the modules' includes against the allowed arrows"
  VERBATIM)

# Modules, lowest first. Each folder's CMakeLists.txt declares one library with
# lookout_module(); sources are found by file name (foo.cc, never *_test.cc).
add_subdirectory(common)
add_subdirectory(hogcore)
add_subdirectory(cascade)
add_subdirectory(datasets)
add_subdirectory(train)
add_subdirectory(detect)
add_subdirectory(tools)
option(LOOKOUT_ROS "Build lookout_node (ros/) when the ROS 1 packages are found" ON)
set(LOOKOUT_ROS_NODE OFF)
if(LOOKOUT_ROS)
  add_subdirectory(ros)
endif()

if(LOOKOUT_FUZZ)
  add_subdirectory(fuzz)
endif()

if(LOOKOUT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install: the program, the libraries, the headers and a CMake package so that
# another project can find_package(lookout) and link lookout::hogcore.
install(EXPORT lookoutTargets NAMESPACE lookout:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lookout)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/lookoutConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lookoutConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lookout)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lookoutConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lookoutConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/lookoutConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lookout)
install(DIRECTORY models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/lookout/models COMPONENT runtime
        FILES_MATCHING PATTERN "*.lkm" PATTERN "*.lsvm" PATTERN "*.md")
include(cmake/Packaging.cmake)
