# The layer check: every library module may include only the modules its arrows allow
# (docs/ARCHITECTURE.md). Run as a script, at build time by the check_layers target that
# every library depends on, and by a CTest test on a tree with a forbidden include:
#
#   cmake -DROOT=<source tree> -P cmake/check_layers.cmake
#
# Exit status 0 when every `#include "<module path>"` of every .h/.cc under the module
# folders is allowed; otherwise one line per violation, "<file>:<line>: <module> may not
# include <header> (<module>)", and a non-zero exit. Tests (tests/) and the program's own
# command files (tools/*.cc) are not modules and are not checked; includes that name no
# module (system and third-party headers) are ignored.

cmake_minimum_required(VERSION 3.25)

if(NOT ROOT)
  message(FATAL_ERROR "check_layers: pass -DROOT=<source tree>")
endif()

# Module folders, most specific first (a file belongs to the first folder that holds it).
set(_modules
  detect/devices/emulation emulation
  detect/devices           devices
  detect/grid              grid
  detect/vision            vision
  detect/pointing          pointing
  tools/run                run
  tools/bench              bench
  common                   common
  hogcore                  hogcore
  cascade                  cascade
  datasets                 datasets
  train                    train
  tools                    tools)

# The arrows: what each module may include besides itself. An entry is a module name or
# one header (a path with a '/'): pointing sees of the devices only their interfaces.
set(_allow_common    "")
set(_allow_hogcore   common)
set(_allow_cascade   hogcore common)
set(_allow_datasets  cascade hogcore common)
set(_allow_train     datasets cascade hogcore grid common)
set(_allow_grid      common)
set(_allow_vision    cascade hogcore common)
set(_allow_devices   common)
set(_allow_emulation devices common)
set(_allow_pointing  grid common detect/devices/pan_unit.h detect/devices/ptu_motion_model.h)
set(_allow_bench     grid common)
# No module lists tools (the program's command files): a library never includes them.
set(_allow_run       pointing grid vision devices emulation train datasets cascade hogcore common)

# Sets ${out} to the module of a repository-relative path, or "" when it is in none.
function(_module_of path out)
  set(_m "")
  list(LENGTH _modules _n)
  math(EXPR _last "${_n} - 1")
  foreach(_i RANGE 0 ${_last} 2)
    math(EXPR _j "${_i} + 1")
    list(GET _modules ${_i} _dir)
    list(GET _modules ${_j} _name)
    string(LENGTH "${_dir}/" _len)
    string(SUBSTRING "${path}" 0 ${_len} _head)
    if(_head STREQUAL "${_dir}/")
      set(_m ${_name})
      break()
    endif()
  endforeach()
  set(${out} "${_m}" PARENT_SCOPE)
endfunction()

set(_violations 0)
set(_dirs "")
list(LENGTH _modules _n)
math(EXPR _last "${_n} - 1")
foreach(_i RANGE 0 ${_last} 2)
  list(GET _modules ${_i} _dir)
  if(NOT _dir STREQUAL "tools")
    list(APPEND _dirs ${ROOT}/${_dir}/*.h ${ROOT}/${_dir}/*.cc)
  endif()
endforeach()
file(GLOB_RECURSE _files LIST_DIRECTORIES false ${_dirs})
list(REMOVE_DUPLICATES _files)
list(SORT _files)

foreach(_file IN LISTS _files)
  file(RELATIVE_PATH _rel ${ROOT} ${_file})
  _module_of("${_rel}" _from)
  if(NOT _from OR _from STREQUAL "tools")
    continue()
  endif()
  set(_allowed ${_from} ${_allow_${_from}})
  # One list element per line: ';' and brackets would split or join CMake list elements.
  file(READ ${_file} _text)
  string(REPLACE ";" "," _text "${_text}")
  string(REPLACE "[" "(" _text "${_text}")
  string(REPLACE "]" ")" _text "${_text}")
  string(REPLACE "\\" "/" _text "${_text}")
  string(REPLACE "\n" ";" _lines "${_text}")
  set(_line_no 0)
  foreach(_line IN LISTS _lines)
    math(EXPR _line_no "${_line_no} + 1")
    if(NOT _line MATCHES "^[ \t]*#[ \t]*include[ \t]*\"([^\"]+)\"")
      continue()
    endif()
    set(_header ${CMAKE_MATCH_1})
    _module_of("${_header}" _to)
    if(NOT _to OR _header IN_LIST _allowed)
      continue()
    endif()
    if(NOT _to IN_LIST _allowed)
      message(NOTICE "${_rel}:${_line_no}: ${_from} may not include ${_header} (${_to})")
      math(EXPR _violations "${_violations} + 1")
    endif()
  endforeach()
endforeach()

if(_violations GREATER 0)
  message(FATAL_ERROR "check_layers: ${_violations} forbidden include(s); the allowed arrows "
                      "are in cmake/check_layers.cmake and docs/ARCHITECTURE.md")
endif()
