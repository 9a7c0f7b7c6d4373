# Unit tests: one cmocka program per tests/unit/test_<module>.c, linked with everything.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ambkit_core PkgConfig::CMOCKA)
  add_test(NAME unit.${name} COMMAND ${name})
  set_tests_properties(unit.${name} PROPERTIES
    ENVIRONMENT "AMBKIT_SAMPLES=${PROJECT_SOURCE_DIR}/samples;AMBKIT_TESTDATA=${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()

# CLI tests: each tests/cli/<name>.sh runs the real binary on samples/.
file(GLOB CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(src ${CLI_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${src})
  set_tests_properties(cli.${name} PROPERTIES
    ENVIRONMENT "AMBKIT=$<TARGET_FILE:ambkit>;AMBKIT_SAMPLES=${PROJECT_SOURCE_DIR}/samples;AMBKIT_TESTDATA=${CMAKE_CURRENT_SOURCE_DIR}/data;AMBKIT_SRC=${PROJECT_SOURCE_DIR}")
endforeach()

if(AMBKIT_FUZZ)
  add_subdirectory(fuzz)
endif()

# install tests (tests/cli/install*.sh): the build tree to install and package from.
# Under ASan the installed binary is the sanitized one; the packaging test then also
# runs it (its Depends gain libasan/libubsan).
foreach(t cli.install cli.install-deb cli.install-pages)
  if(TEST ${t})
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT
      "AMBKIT_BUILD=${PROJECT_BINARY_DIR};AMBKIT_CMAKE=${CMAKE_COMMAND};AMBKIT_CPACK=${CMAKE_CPACK_COMMAND}")
  endif()
endforeach()
