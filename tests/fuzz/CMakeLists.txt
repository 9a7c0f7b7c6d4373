# libFuzzer targets, built with -DAMBKIT_FUZZ=ON and clang:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DAMBKIT_FUZZ=ON && scripts/fuzz.sh 600
# The acquisition library is compiled again here with coverage instrumentation and
# AddressSanitizer + UBSan, so the fuzzers see into the readers.
# A new target is one line: ambkit_fuzzer(fuzz_x SOURCES fuzz_x.c [more.c] [LIBS libs])
# (seeds, if any, in tests/fuzz/seeds/fuzz_x/; scripts/fuzz.sh runs every fuzz_* target).
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AMBKIT_FUZZ needs clang: CC=clang CXX=clang++ cmake -DAMBKIT_FUZZ=ON")
endif()
set(FUZZ_FLAGS -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
  -fno-sanitize-recover=undefined)
pkg_check_modules(FUZZ_ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(FUZZ_ISAL REQUIRED IMPORTED_TARGET libisal)   # the .amb CRC

file(GLOB FUZZ_ACQ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/acquisition/*.c
  ${PROJECT_SOURCE_DIR}/acquisition/base/*.c)
list(FILTER FUZZ_ACQ_SOURCES EXCLUDE REGEX "acq_comedi\\.c$")
add_library(fuzz_acq STATIC ${FUZZ_ACQ_SOURCES})
target_compile_options(fuzz_acq PRIVATE ${FUZZ_FLAGS})
target_include_directories(fuzz_acq PUBLIC ${PROJECT_SOURCE_DIR}/acquisition
  ${PROJECT_SOURCE_DIR}/acquisition/internal ${PROJECT_SOURCE_DIR}/acquisition/base)
get_property(FUZZ_ACQ_GENERATED GLOBAL PROPERTY AMB_ACQ_GENERATED)   # acq_num_pow5.h
target_include_directories(fuzz_acq PRIVATE ${FUZZ_ACQ_GENERATED})
add_dependencies(fuzz_acq acq_num_pow5)
target_link_libraries(fuzz_acq PUBLIC PkgConfig::FFTW3 PkgConfig::MATIO PkgConfig::FUZZ_ZLIB PkgConfig::FUZZ_ISAL
  ${MATH_LIB})

add_custom_target(fuzzers)
function(ambkit_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_compile_options(${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE fuzz_acq ${F_LIBS})
  add_dependencies(fuzzers ${name})
endfunction()

ambkit_fuzzer(fuzz_csv SOURCES fuzz_csv.c)
ambkit_fuzzer(fuzz_amb SOURCES fuzz_amb.c)
ambkit_fuzzer(fuzz_mat SOURCES fuzz_mat.c)   # acq_mat.c itself, not the program's module
ambkit_fuzzer(fuzz_tcp_block SOURCES fuzz_tcp_block.c)
# The rig description: rig_load over yaml_doc/qty (libfyaml itself is not instrumented).
ambkit_fuzzer(fuzz_yaml SOURCES fuzz_yaml.c ${PROJECT_SOURCE_DIR}/src/rig_load.c ${PROJECT_SOURCE_DIR}/src/rig_channels.c ${PROJECT_SOURCE_DIR}/src/yaml_doc.c ${PROJECT_SOURCE_DIR}/src/qty.c ${PROJECT_SOURCE_DIR}/ident/rotor_desc.c LIBS PkgConfig::FYAML)
target_include_directories(fuzz_yaml PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/ident ${PROJECT_SOURCE_DIR}/balance)
