# Cross build for arm64 Debian (scripts/cross_arm64.sh): Debian's cross compiler
# (g++-aarch64-linux-gnu) against an arm64 sysroot (scripts/arm64_sysroot.sh), given as
# -DLOOKOUT_SYSROOT=DIR (or the environment's LOOKOUT_SYSROOT). Programs built for the
# target (tests, gtest discovery) run under qemu-aarch64-static with the sysroot's
# libraries (CMAKE_CROSSCOMPILING_EMULATOR).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
if(NOT LOOKOUT_SYSROOT)
  set(LOOKOUT_SYSROOT "$ENV{LOOKOUT_SYSROOT}")
endif()
if(NOT LOOKOUT_SYSROOT OR NOT EXISTS "${LOOKOUT_SYSROOT}/usr/include")
  message(FATAL_ERROR "aarch64 toolchain: give -DLOOKOUT_SYSROOT=DIR, an arm64 sysroot (scripts/arm64_sysroot.sh)")
endif()
set(LOOKOUT_SYSROOT "${LOOKOUT_SYSROOT}" CACHE PATH "arm64 sysroot")
set(ENV{LOOKOUT_SYSROOT} "${LOOKOUT_SYSROOT}")  # for try_compile projects
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES LOOKOUT_SYSROOT)
set(CMAKE_SYSROOT "${LOOKOUT_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${LOOKOUT_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L "${LOOKOUT_SYSROOT}")
