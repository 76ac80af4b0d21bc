# The Debian package (CPack DEB): `cpack -G DEB` in a build folder, or scripts/package_check.sh
# which builds it portable (-DLOOKOUT_NATIVE=OFF) and installs it on a clean Debian 12 root.
# The package is the component "runtime": the program, the shipped models and their notes,
# the robot configuration (/etc/lookout/robot.yml, a conffile: configs/robot.example.yml),
# and lookout.service (`lookout run --config /etc/lookout/robot.yml`). The libraries are
# static (lookout_module), so they live inside the program; the headers, static libraries
# and CMake package of `cmake --install` are for developers and stay out of it.
# Depends: dpkg-shlibdeps on the program (native builds), or LOOKOUT_DEB_DEPENDS given
# (a cross build, whose target libraries dpkg-shlibdeps cannot look up:
# scripts/cross_arm64.sh passes the native package's list, the names being the same).
set(LOOKOUT_ETC_DIR "/etc/lookout")
set(LOOKOUT_DEB_DEPENDS "" CACHE STRING "Depends of the .deb (empty: dpkg-shlibdeps)")

set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
# The unit names the package's paths (/usr/bin/lookout), whatever CMAKE_INSTALL_PREFIX is.
set(LOOKOUT_PACKAGE_BINDIR "${CPACK_PACKAGING_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}")
set(LOOKOUT_PACKAGE_DATADIR "${CPACK_PACKAGING_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}")
configure_file(${PROJECT_SOURCE_DIR}/packaging/lookout.service.in
               ${PROJECT_BINARY_DIR}/packaging/lookout.service @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/packaging/lookout.service
        DESTINATION lib/systemd/system COMPONENT runtime)
# Absolute, so only for the package (a component install): a plain
# `cmake --install --prefix DIR` never writes the build machine's /etc.
install(FILES ${PROJECT_SOURCE_DIR}/configs/robot.example.yml DESTINATION ${LOOKOUT_ETC_DIR}
        RENAME robot.yml COMPONENT runtime EXCLUDE_FROM_ALL)
install(FILES ${PROJECT_SOURCE_DIR}/configs/robot.example.yml ${PROJECT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lookout COMPONENT runtime)
file(WRITE ${PROJECT_BINARY_DIR}/packaging/conffiles "${LOOKOUT_ETC_DIR}/robot.yml\n")

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lookout)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "laser tracking, PTU camera pointing and pedestrian detection for a mobile robot")
set(CPACK_PACKAGE_CONTACT "lookout developers <lookout@localhost>")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME lookout)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lookout_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "lookout finds moving obstacles with a 2D laser, points a pan-tilt camera at the nearest\none and tells whether it is a person; lookout.service runs the robot loop on\n/etc/lookout/robot.yml.")
if(CMAKE_CROSSCOMPILING)
  # dpkg --print-architecture names the build machine's; the target's instead.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
    set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  else()
    message(FATAL_ERROR "Packaging.cmake: no Debian architecture for ${CMAKE_SYSTEM_PROCESSOR}")
  endif()
endif()
if(LOOKOUT_DEB_DEPENDS)
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "${LOOKOUT_DEB_DEPENDS}")
else()
  set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
endif()
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_BINARY_DIR}/packaging/conffiles ${PROJECT_SOURCE_DIR}/packaging/postinst
    ${PROJECT_SOURCE_DIR}/packaging/prerm ${PROJECT_SOURCE_DIR}/packaging/postrm)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
