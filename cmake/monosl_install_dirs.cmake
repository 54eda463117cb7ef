# Run when installing (cmake --install, the Debian packages): the folders that
# depend on the prefix given then, as GNUInstallDirs would have chosen them
# for it. The prefix /usr (a distribution's package) puts the configuration
# in /etc and the Python package where Debian's python3 keeps packaged
# modules; any other prefix keeps both under itself.
#   MONOSL_INSTALL_SYSCONFDIR   absolute: /etc, or <prefix>/etc
#   MONOSL_INSTALL_PYTHONDIR    relative to the prefix: lib/python3/dist-packages, or lib/python3.X/dist-packages
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(MONOSL_INSTALL_SYSCONFDIR /etc)
  set(MONOSL_INSTALL_PYTHONDIR lib/python3/dist-packages)
else()
  set(MONOSL_INSTALL_SYSCONFDIR "${CMAKE_INSTALL_PREFIX}/etc")
  set(MONOSL_INSTALL_PYTHONDIR "lib/python${MONOSL_PYTHON_VERSION}/dist-packages")
endif()
if(MONOSL_PYTHON_PACKAGE_DIR)
  set(MONOSL_INSTALL_PYTHONDIR "${MONOSL_PYTHON_PACKAGE_DIR}")
endif()
