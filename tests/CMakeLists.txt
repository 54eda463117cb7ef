# monosl as its users get it: configured, installed (a staged DESTDIR
# install, made once and shared by the tests after it), built against by
# another project, made into Debian packages, and installed by pip.
set(stage ${CMAKE_BINARY_DIR}/stage)
set(staged_prefix ${stage}${CMAKE_INSTALL_PREFIX})
set(environment "MONOSL_TEST_TIME_SCALE=${MONOSL_TEST_TIME_SCALE}" "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}")

add_test(NAME install_staged COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/stage.sh ${CMAKE_BINARY_DIR} ${stage} ${CMAKE_INSTALL_PREFIX} ${CMAKE_INSTALL_LIBDIR})
set_tests_properties(install_staged PROPERTIES FIXTURES_SETUP staged_install LABELS install)

# tests/consumer/ built with find_package against the staged install, and run.
add_test(NAME install_consumer COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh
         ${staged_prefix} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_BINARY_DIR}/consumer)
# A program built with monosl.pc's flags alone.
add_test(NAME install_pkg_config COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/pkg_config.sh
         ${staged_prefix} ${CMAKE_INSTALL_LIBDIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(install_consumer install_pkg_config PROPERTIES FIXTURES_REQUIRED staged_install
  ENVIRONMENT "${environment}" COST 60 LABELS install)

# The optional parts on a machine without their packages: AUTO leaves them
# out and says why, an explicit ON fails naming what to install.
add_test(NAME configure_parts COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/configure/parts.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/configure-parts)
set_tests_properties(configure_parts PROPERTIES COST 70 LABELS configure)

# The Debian packages: made by CPack, installed into a scratch root, checked, removed.
find_program(DPKG dpkg)
if(DPKG)
  add_test(NAME install_debian_packages COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/debian_packages.sh
           ${CMAKE_BINARY_DIR} ${PROJECT_VERSION} ${MONOSL_HAS_STATION} ${MONOSL_HAS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
  set_tests_properties(install_debian_packages PROPERTIES ENVIRONMENT "${environment}" COST 200 LABELS package)
endif()

# `pip install --no-build-isolation .` into a virtual environment that sees
# Debian's numpy, and the package used from there.
if(MONOSL_HAS_PYTHON)
  add_test(NAME install_pip COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/pip.sh
           ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/pip-test ${Python3_EXECUTABLE})
  math(EXPR timeout "900 * ${MONOSL_TEST_TIME_SCALE}")
  set_tests_properties(install_pip PROPERTIES ENVIRONMENT "${environment}" COST 200 TIMEOUT ${timeout} LABELS package)
endif()
