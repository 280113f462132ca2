# The Debian package: `cpack --config BUILD/CPackConfig.cmake`, or tools/package, which
# leaves out/contourd_<version>_<arch>.deb. Only the component `contourd` goes in (the virtual
# cell, component `cell`, would drag in MuJoCo); the package has its own prefix /usr whatever
# CMAKE_INSTALL_PREFIX is, and the install-time rules of config/CMakeLists.txt (the unit's
# ExecStart, the udev directory) follow it.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME contourd)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})  # what `contourd --version` prints
set(CPACK_PACKAGE_VENDOR "contourd")
set(CPACK_PACKAGE_CONTACT "contourd maintainers <contourd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "supervisory controller for robotic contour following with a compliant tool")
set(CPACK_PACKAGE_DESCRIPTION
    "contourd is a real-time daemon that lets an operator steer an ABB industrial robot along a\n"
    "surface with a joystick while it keeps a compliant tool on that surface and normal to it.\n"
    "The package installs the daemon, its systemd unit (not enabled), udev rules for the\n"
    "joystick, IIO ADC, GPIO chip and PM QoS device, the contourd system user, the default\n"
    "configuration /etc/contourd/contourd.yaml and the RAPID modules for the robot controller\n"
    "(/usr/share/contourd/rapid).")
string(REPLACE ";" "" CPACK_PACKAGE_DESCRIPTION "${CPACK_PACKAGE_DESCRIPTION}")

# Install with DESTDIR=staging and CMAKE_INSTALL_PREFIX=/usr, the component contourd only. DESTDIR
# because of the absolute /etc paths; with it CPack installs with CPACK_INSTALL_PREFIX (which would
# default to CMAKE_INSTALL_PREFIX, /usr/local in a plain build).
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_CMAKE_PROJECTS "${CMAKE_BINARY_DIR};${PROJECT_NAME};contourd;/")
set(CPACK_STRIP_FILES ON)
# cpack (and `ninja install`) would first build the whole tree, tests included; the package needs
# only contourd, which tools/package builds (and ctest's package.deb finds built).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE contourd_deb_arch
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE contourd_dpkg_rc ERROR_QUIET)
if(NOT contourd_dpkg_rc EQUAL 0 OR contourd_deb_arch STREQUAL "")
  set(contourd_deb_arch amd64)  # not a Debian machine: cpack will not run here anyway
endif()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${contourd_deb_arch})
set(CPACK_DEBIAN_FILE_NAME "contourd_${PROJECT_VERSION}_${contourd_deb_arch}.deb")
set(CPACK_DEBIAN_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CPACK_PACKAGE_CONTACT}")
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
# Depends: the Debian runtime libraries the binary links, from dpkg-shlibdeps; plus what postinst
# needs to create the user (systemd-sysusers, from systemd, or adduser).
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser | systemd")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "udev")

# The configuration is a conffile (dpkg keeps the integrator's edits on upgrade and asks); CPack
# does not mark /etc files itself. Maintainer scripts: config/debian/.
configure_file(${CMAKE_CURRENT_LIST_DIR}/debian/conffiles.in ${CMAKE_BINARY_DIR}/debian/conffiles @ONLY)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_BINARY_DIR}/debian/conffiles
    ${CMAKE_CURRENT_LIST_DIR}/debian/postinst
    ${CMAKE_CURRENT_LIST_DIR}/debian/prerm
    ${CMAKE_CURRENT_LIST_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

include(CPack)
