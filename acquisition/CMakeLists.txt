# amb_acq: readers, calibration, keyphasor and angle, synchronous vectors, spectra.
# base/ is the bottom layer every stage links (its own target, amb_base).
add_subdirectory(base)
file(GLOB ACQ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
if(NOT COMEDI_FOUND)
  list(FILTER ACQ_SOURCES EXCLUDE REGEX "acq_comedi\\.c$")
endif()
# The .mat reader and writer over matio are the module ambkit-mat.so (below), which the
# program loads when a .mat file is read or written (acq_matload.c).
set(ACQ_MAT_MODULE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/acq_mat.c
  ${CMAKE_CURRENT_SOURCE_DIR}/acq_mat_writer.c ${CMAKE_CURRENT_SOURCE_DIR}/acq_mat_module.c)
list(REMOVE_ITEM ACQ_SOURCES ${ACQ_MAT_MODULE_SOURCES})
# The Eisel-Lemire parser's 128-bit powers of five (acq_num_el.c), computed at build time
# with exact integer arithmetic by a small C program (nothing pasted).
add_executable(acq_num_pow5_gen ${CMAKE_CURRENT_SOURCE_DIR}/gen/acq_num_pow5_gen.c)
set(ACQ_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${ACQ_GENERATED}/acq_num_pow5.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${ACQ_GENERATED}
  COMMAND acq_num_pow5_gen > ${ACQ_GENERATED}/acq_num_pow5.h
  DEPENDS acq_num_pow5_gen VERBATIM)
add_custom_target(acq_num_pow5 DEPENDS ${ACQ_GENERATED}/acq_num_pow5.h)
set_property(GLOBAL PROPERTY AMB_ACQ_GENERATED ${ACQ_GENERATED})
add_library(amb_acq STATIC ${ACQ_SOURCES} ${ACQ_GENERATED}/acq_num_pow5.h)
target_include_directories(amb_acq PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal ${ACQ_GENERATED})
pkg_check_modules(ZLIB REQUIRED IMPORTED_TARGET zlib)
pkg_check_modules(ISAL REQUIRED IMPORTED_TARGET libisal)   # crc32 of .amb blocks, folded
target_link_libraries(amb_acq PUBLIC amb_base PkgConfig::FFTW3 PkgConfig::ZLIB
                      PkgConfig::ISAL ${MATH_LIB})
ambkit_module(mat SOURCES ${ACQ_MAT_MODULE_SOURCES}
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/internal
  LIBS PkgConfig::MATIO ${MATH_LIB})
if(COMEDI_FOUND)
  target_link_libraries(amb_acq PUBLIC PkgConfig::COMEDI)
  target_compile_definitions(amb_acq PUBLIC AMBKIT_HAVE_COMEDI=1)
endif()
find_package(Threads REQUIRED)   # FFTW's planner lock (synvec_extract.c)
target_link_libraries(amb_acq PUBLIC Threads::Threads)
