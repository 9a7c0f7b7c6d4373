# The ambkit program: command table, rig description, reports.
file(GLOB AMBKIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
list(REMOVE_ITEM AMBKIT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.c)
add_library(ambkit_core STATIC ${AMBKIT_SOURCES})
target_include_directories(ambkit_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ambkit_core PUBLIC amb_ident amb_balance amb_plots amb_acq
  PkgConfig::JANSSON PkgConfig::FYAML PkgConfig::NETTLE)
add_executable(ambkit main.c)
target_link_libraries(ambkit PRIVATE ambkit_core)
# the modules the program loads on demand (scripts/cmake/modules.cmake) come with it
get_property(AMBKIT_MODULE_TARGETS GLOBAL PROPERTY AMBKIT_MODULES)
add_dependencies(ambkit ${AMBKIT_MODULE_TARGETS})
