# Unit tests: one cmocka program per tests/unit/test_<module>.c. A test of the base, of
# balance/ or of plots/ links only that stage (so its link line shows what the stage
# pulls in: no FFTW, matio or Comedi for balance and plots); the others link the core.
file(GLOB UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
# Unit tests test a stage from the inside: they see its internal headers too
# (docs/develop.md, "Public and internal headers").
set(AMB_INTERNAL_INCLUDES ${PROJECT_SOURCE_DIR}/acquisition/internal
  ${PROJECT_SOURCE_DIR}/ident/internal ${PROJECT_SOURCE_DIR}/balance/internal
  ${PROJECT_SOURCE_DIR}/plots/internal)
foreach(src ${UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set(stage ambkit_core)
  if(name MATCHES "^test_ic_" AND NOT name STREQUAL "test_ic_json")   # ic_json is in src/
    set(stage amb_balance)
  elseif(name MATCHES "^test_plot_")
    set(stage amb_plots)
  elseif(name STREQUAL "test_amb_base")
    set(stage amb_base)
  endif()
  target_link_libraries(${name} PRIVATE ${stage} PkgConfig::CMOCKA)
  target_include_directories(${name} PRIVATE ${AMB_INTERNAL_INCLUDES})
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
    # cpack and cmake --install both write into the build tree (install manifest,
    # _CPack_Packages): run them one at a time (they failed together under -j2).
    set_property(TEST ${t} PROPERTY RESOURCE_LOCK ambkit_build_tree_install)
  endif()
endforeach()
# restructure: the house checks over the tree (docs/develop.md): sizes of files and
# functions, and the layering read from the #include lines.
add_test(NAME check.sizes COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check/sizes.py
  ${PROJECT_SOURCE_DIR} --known ${CMAKE_CURRENT_SOURCE_DIR}/check/sizes-known.txt)
add_test(NAME check.layers COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/check/layers.py
  ${PROJECT_SOURCE_DIR})

# keyangle (issue 11): unit.test_ident_ratio runs again. The whole-response residual of
# Method 2 on step-key run-ups was 1.20-1.21 x the noise with a least-squares fit of the
# key's mid-point edge times (their quantisation error, correlated over hundreds of
# revolutions, left 0.18 deg rms in the 1X phases); with the interval-censored fit of the
# edges (acquisition/acq_keycens.h) it is 1.026 (measured; the ideal key: 1.00-1.02).
# solvers (issue 17): the model benchmark program, built only on demand
# (`cmake --build build --target bench_model`, as tests/bench/bench_model.sh and
# run-all.sh do), so that its include paths and libraries come from the targets and
# cannot drift from the tree's layout again.
add_executable(bench_model EXCLUDE_FROM_ALL bench/bench_model.c)
target_link_libraries(bench_model PRIVATE amb_ident)
target_include_directories(bench_model PRIVATE ${AMB_INTERNAL_INCLUDES}
  ${CMAKE_CURRENT_SOURCE_DIR}/unit)

# csvspeed: the CSV fast path's portable forms, tested whatever this machine's CPU has
# (the default build of test_acq_csv_fast takes the AVX2 form where the CPU has it).
foreach(form NO_AVX2 NO_SIMD)
  string(TOLOWER ${form} lower)
  add_executable(test_acq_csv_fast_${lower} unit/test_acq_csv_fast.c
                 ${PROJECT_SOURCE_DIR}/acquisition/acq_csv_fast.c)
  target_compile_definitions(test_acq_csv_fast_${lower} PRIVATE ACQ_CSV_${form}=1)
  target_link_libraries(test_acq_csv_fast_${lower} PRIVATE ambkit_core PkgConfig::CMOCKA)
  target_include_directories(test_acq_csv_fast_${lower} PRIVATE ${AMB_INTERNAL_INCLUDES})
  add_test(NAME unit.test_acq_csv_fast_${lower} COMMAND test_acq_csv_fast_${lower})
endforeach()
# despike (issue 17): tests/cli/despike_exact.sh runs test_acq_despike_exact on logs of
# the three sample rigs it simulates (the fast scan against the plain algorithm).
if(TEST cli.despike_exact)
  set_property(TEST cli.despike_exact APPEND PROPERTY ENVIRONMENT
    "AMBKIT_DESPIKE_EXACT=$<TARGET_FILE:test_acq_despike_exact>")
endif()
# startup (issue 17): the unit tests reach the canvas and the .mat reader through their
# loaders, which look for the modules (ambkit-canvas.so, ambkit-mat.so) beside the
# program: for a test program, in the folder the ambkit program is built in.
get_property(AMB_UNIT_TESTS DIRECTORY PROPERTY TESTS)
foreach(t ${AMB_UNIT_TESTS})
  if(t MATCHES "^unit\\.")
    set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "AMBKIT_MODULE_DIR=${AMBKIT_MODULE_OUT}")
  endif()
endforeach()
# test_acq_mat writes its .mat files with matio itself (the program no longer links it)
target_link_libraries(test_acq_mat PRIVATE PkgConfig::MATIO)
