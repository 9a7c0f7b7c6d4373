# The ambkit program: command table, rig description, reports.
file(GLOB AMBKIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM AMBKIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.c
  ${CMAKE_CURRENT_SOURCE_DIR}/num_module.c)
add_library(ambkit_core STATIC ${AMBKIT_SOURCES})
target_include_directories(ambkit_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ambkit_core PUBLIC amb_ident amb_balance amb_plots amb_acq
  PkgConfig::JANSSON PkgConfig::FYAML PkgConfig::NETTLE)
# The program: main.c's table and the commands that need no numerical library (rig,
# info, convert, serve); the linker takes from the archives only what they call, and
# --as-needed leaves out the libraries nothing of that calls.
add_executable(ambkit main.c)
target_link_libraries(ambkit PRIVATE ambkit_core)
# The numerics module ambkit-num.so (num_module.h): the other commands, with everything
# under them from the archives, loaded by the program when one of them is run or its help
# asked for. Self-contained: --exclude-libs hides the archives' symbols in it, so its
# calls stay inside it (no interposition by the program's own copies, no PLT).
ambkit_module(num SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/num_module.c LIBS ambkit_core)
target_link_options(ambkit_module_num PRIVATE "LINKER:--exclude-libs,ALL")
# the modules the program loads on demand (scripts/cmake/modules.cmake) come with it
get_property(AMBKIT_MODULE_TARGETS GLOBAL PROPERTY AMBKIT_MODULES)
add_dependencies(ambkit ${AMBKIT_MODULE_TARGETS})
