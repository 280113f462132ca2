# Installation of everything around the contourd binary: the configuration, the systemd
# unit, the udev rules, the sysusers.d and tmpfiles.d files and the RAPID modules; all in the
# default component `contourd` (the one the .deb holds, config/packaging.cmake).
#
# Locations (GNUInstallDirs; PREFIX is CMAKE_INSTALL_PREFIX *at install time*, so that
# `cmake --install build --prefix P` and CPack's own prefix /usr are both honoured):
#   PREFIX/bin/contourd                          (src/daemon/CMakeLists.txt)
#   CONTOURD_CONFIG_DIR/contourd.yaml            /etc/contourd, whatever the prefix; never
#                                                overwritten once edited (see below)
#   PREFIX/share/contourd/contourd.yaml          the pristine default
#   PREFIX/lib/systemd/system/contourd.service   generated from contourd.service.in
#   udev: CONTOURD_UDEV_RULES_DIR/60-contourd.rules
#   PREFIX/lib/sysusers.d/contourd.conf, PREFIX/lib/tmpfiles.d/contourd.conf
#   PREFIX/share/contourd/rapid/                 rapid/*.mod, README.md, PROTOCOL.md
# DESTDIR is honoured throughout (file(INSTALL) prepends it, also to the absolute paths).

set(CONTOURD_CONFIG_DIR "/etc/contourd" CACHE PATH
    "Directory of the installed contourd.yaml (absolute, an FHS location whatever the prefix)")
set(CONTOURD_UDEV_RULES_DIR "" CACHE PATH
    "Directory of the installed udev rules; empty: /usr/lib/udev/rules.d when installing with the prefix /usr, else /etc/udev/rules.d (decided at install time)")
if(NOT IS_ABSOLUTE "${CONTOURD_CONFIG_DIR}")
  message(FATAL_ERROR "CONTOURD_CONFIG_DIR must be an absolute path, not '${CONTOURD_CONFIG_DIR}'")
endif()

# The code below runs at install time (cmake_install.cmake): @VAR@ is filled in now, ${VAR} then.

# The configuration: a new install gets it; an existing one that differs (edited by the
# integrator) is left alone and the new default goes beside it as contourd.yaml.dist.
set(install_config [=[
set(contourd_yaml_src "@CMAKE_CURRENT_SOURCE_DIR@/contourd.yaml")
set(contourd_yaml_installed "$ENV{DESTDIR}@CONTOURD_CONFIG_DIR@/contourd.yaml")
set(contourd_yaml_name contourd.yaml)
if(EXISTS "${contourd_yaml_installed}")
  file(SHA256 "${contourd_yaml_installed}" contourd_yaml_old)
  file(SHA256 "${contourd_yaml_src}" contourd_yaml_new)
  if(NOT contourd_yaml_old STREQUAL contourd_yaml_new)
    message(STATUS "contourd: ${contourd_yaml_installed} differs from the default (edited): "
                   "kept as it is; the new default installed beside it as contourd.yaml.dist")
    set(contourd_yaml_name contourd.yaml.dist)
  endif()
endif()
file(INSTALL DESTINATION "@CONTOURD_CONFIG_DIR@" TYPE FILE
     PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ
     RENAME "${contourd_yaml_name}" FILES "${contourd_yaml_src}")
]=])
string(CONFIGURE "${install_config}" install_config @ONLY)
install(CODE "${install_config}" COMPONENT contourd)
install(FILES contourd.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/contourd COMPONENT contourd)

# The systemd unit, generated at install time so that its ExecStart names the binary where this
# install puts it (PREFIX/bin: /usr/bin in the package, /usr/local/bin for a plain install). Each
# (DESTDIR, prefix) pair gets its own generated copy, so concurrent installs do not mix them.
set(install_unit [=[
set(CONTOURD_FULL_BINDIR "@CMAKE_INSTALL_BINDIR@")
if(NOT IS_ABSOLUTE "${CONTOURD_FULL_BINDIR}")
  set(CONTOURD_FULL_BINDIR "${CMAKE_INSTALL_PREFIX}/${CONTOURD_FULL_BINDIR}")
endif()
set(CONTOURD_DATA_DIR "@CMAKE_INSTALL_DATADIR@/contourd")
if(NOT IS_ABSOLUTE "${CONTOURD_DATA_DIR}")
  set(CONTOURD_DATA_DIR "${CMAKE_INSTALL_PREFIX}/${CONTOURD_DATA_DIR}")
endif()
set(CONTOURD_CONFIG_DIR "@CONTOURD_CONFIG_DIR@")
string(MD5 contourd_unit_key "$ENV{DESTDIR}|${CMAKE_INSTALL_PREFIX}")
set(contourd_unit "@CMAKE_CURRENT_BINARY_DIR@/install-time/${contourd_unit_key}/contourd.service")
configure_file("@CMAKE_CURRENT_SOURCE_DIR@/contourd.service.in" "${contourd_unit}" @ONLY)
file(INSTALL DESTINATION "${CMAKE_INSTALL_PREFIX}/lib/systemd/system" TYPE FILE
     FILES "${contourd_unit}")
]=])
string(CONFIGURE "${install_unit}" install_unit @ONLY)
install(CODE "${install_unit}" COMPONENT contourd)

# udev rules: the package (prefix /usr) puts them with the system's, /usr/lib/udev/rules.d; any
# other prefix into /etc/udev/rules.d, the only other directory udev reads. A relative
# CONTOURD_UDEV_RULES_DIR is taken under the prefix.
set(install_udev [=[
set(contourd_udev_dir "@CONTOURD_UDEV_RULES_DIR@")
string(REGEX REPLACE "/+$" "" contourd_prefix "${CMAKE_INSTALL_PREFIX}")
if(contourd_udev_dir STREQUAL "")
  if(contourd_prefix STREQUAL "/usr")
    set(contourd_udev_dir /usr/lib/udev/rules.d)
  else()
    set(contourd_udev_dir /etc/udev/rules.d)
  endif()
elseif(NOT IS_ABSOLUTE "${contourd_udev_dir}")
  set(contourd_udev_dir "${CMAKE_INSTALL_PREFIX}/${contourd_udev_dir}")
endif()
file(INSTALL DESTINATION "${contourd_udev_dir}" TYPE FILE
     FILES "@CMAKE_CURRENT_SOURCE_DIR@/60-contourd.rules")
]=])
string(CONFIGURE "${install_udev}" install_udev @ONLY)
install(CODE "${install_udev}" COMPONENT contourd)

# The user and group, and the directories a manual run needs (contourd.tmpfiles says why). systemd
# reads these from PREFIX/lib (not the multiarch CMAKE_INSTALL_LIBDIR).
install(FILES contourd.sysusers DESTINATION lib/sysusers.d RENAME contourd.conf COMPONENT contourd)
install(FILES contourd.tmpfiles DESTINATION lib/tmpfiles.d RENAME contourd.conf COMPONENT contourd)

# The RAPID modules the integrator loads on the robot controller, with their documentation.
file(GLOB rapid_modules CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/rapid/*.mod)
install(FILES ${rapid_modules} ${CMAKE_SOURCE_DIR}/rapid/README.md ${CMAKE_SOURCE_DIR}/rapid/PROTOCOL.md
        DESTINATION ${CMAKE_INSTALL_DATADIR}/contourd/rapid COMPONENT contourd)
