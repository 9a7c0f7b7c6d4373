# amb_base: status codes, diagnostics (amb_diag) and checked allocation (amb_alloc with
# fault injection). Every stage links it; it links nothing but the C library. It lives in
# a subfolder of acquisition/ because the product's top-level layout is fixed (see
# docs/develop.md, "Layering").
add_library(amb_base STATIC amb_base.c amb_module.c)
target_include_directories(amb_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# amb_module.c: dlopen of the modules (scripts/cmake/modules.cmake); a program that links
# the base exports the amb_* and acq_* functions the modules call.
target_link_libraries(amb_base PUBLIC ${CMAKE_DL_LIBS})
target_link_options(amb_base INTERFACE
  "LINKER:--dynamic-list=${CMAKE_CURRENT_SOURCE_DIR}/amb_module.dynlist")
