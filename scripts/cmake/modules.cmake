# modules.cmake - ambkit's loadable modules (acquisition/base/amb_module.h): the code
# over OpenCV, over matio, and the commands over the numerical libraries (BLAS, LAPACK,
# SuiteSparse, ARPACK, FFTW: src/num_module.h), built as MODULE libraries
# ambkit-<name>.so that the program dlopens the first time a command needs them, so that
# their ~85 shared libraries are not loaded by every run. Included by the top-level
# CMakeLists.txt, before the stages' folders.
#
# The stages' static libraries are linked into the numerics module as well as into the
# program, so they are compiled as position-independent code; with
# -fno-semantic-interposition the compiler still inlines and calls their functions
# directly, as in the program's position-independent executable.
#
# ambkit_module(<name> SOURCES ... [LIBS ...] [INCLUDES ...]) makes the target
# ambkit_module_<name>: the file ambkit-<name>.so beside the program in the build tree
# (build/src/, where the program looks first), installed to lib/ambkit (where an
# installed program looks: <bindir>/../lib/ambkit). Compiled and linked with the flags
# of the tree (the sanitizers too); every symbol hidden but the module's table. The
# module's calls into ambkit (amb_alloc, acq_diag_put, ...) are resolved against the
# program, which exports the amb_* and acq_* functions for them (amb_module.dynlist,
# a link option of amb_base).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
set(AMBKIT_MODULE_OUT ${PROJECT_BINARY_DIR}/src)
set(AMBKIT_MODULE_INSTALL_DIR lib/ambkit)
function(ambkit_module name)
  cmake_parse_arguments(M "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
  set(t ambkit_module_${name})
  add_library(${t} MODULE ${M_SOURCES})
  set_target_properties(${t} PROPERTIES PREFIX "" OUTPUT_NAME ambkit-${name} SUFFIX ".so"
    LIBRARY_OUTPUT_DIRECTORY ${AMBKIT_MODULE_OUT}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${t} PRIVATE ${M_INCLUDES}
    $<TARGET_PROPERTY:amb_base,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(${t} PRIVATE ${M_LIBS})
  install(TARGETS ${t} LIBRARY DESTINATION ${AMBKIT_MODULE_INSTALL_DIR})
  set_property(GLOBAL APPEND PROPERTY AMBKIT_MODULES ${t})
endfunction()
