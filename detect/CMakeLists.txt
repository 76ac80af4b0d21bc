# detect/ is four libraries, and a fifth for the emulators:
#  grid     laser occupancy grid, moving objects, tracks (depends on common only);
#  vision   the sliding-window pedestrian detector (cascade, hogcore);
#  devices  what talks to hardware: serial line, pseudo-terminal, PTU and SCIP/Hokuyo
#           drivers, video camera (common only);
#  pointing geometry, pan planner, target choice, fusion, the runtime loop (grid, and of
#           the devices only their interfaces pan_unit.h and ptu_motion_model.h);
#  emulation the PTU and Hokuyo emulators on pseudo-terminals (devices), linked only by
#           the program and tests.
# The allowed includes are checked at build time (cmake/check_layers.cmake).
lookout_module(NAME grid DIR ${CMAKE_CURRENT_SOURCE_DIR}/grid
  DEPS lookout::common Eigen3::Eigen ${OpenCV_LIBS})
lookout_module(NAME vision DIR ${CMAKE_CURRENT_SOURCE_DIR}/vision
  DEPS lookout::scoring lookout::cascade lookout::hogcore lookout::common ${OpenCV_LIBS} TBB::tbb)
lookout_module(NAME devices DIR ${CMAKE_CURRENT_SOURCE_DIR}/devices
  DEPS lookout::common Threads::Threads ${OpenCV_LIBS})
lookout_module(NAME emulation DIR ${CMAKE_CURRENT_SOURCE_DIR}/devices/emulation
  DEPS lookout::devices lookout::common Threads::Threads)
lookout_module(NAME pointing DIR ${CMAKE_CURRENT_SOURCE_DIR}/pointing
  DEPS lookout::grid lookout::devices lookout::common Eigen3::Eigen ${OpenCV_LIBS})
add_library(lookout_detect INTERFACE)
add_library(lookout::detect ALIAS lookout_detect)
set_target_properties(lookout_detect PROPERTIES EXPORT_NAME detect)
target_link_libraries(lookout_detect INTERFACE lookout::grid lookout::vision lookout::devices
  lookout::pointing)
install(TARGETS lookout_detect EXPORT lookoutTargets)
