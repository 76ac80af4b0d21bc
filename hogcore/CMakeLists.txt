lookout_module(NAME hogcore DIR ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS lookout::common opencv_core opencv_imgproc)
# The AVX-512 copies of the kernels (simd_target.h): GCC 12 reports its own intrinsics'
# undefined sources (_mm512_undefined_*) as maybe-uninitialized once inlined.
# (A GCC option: clang, the sanitizer pass's compiler, has no such warning and would warn
# about the unknown option.)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(hog_extractor.cc linear_resize.cc
    PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
