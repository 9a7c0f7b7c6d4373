# amb_base: status codes, diagnostics (amb_diag) and checked allocation (amb_alloc with
# fault injection). Every stage links it; it links nothing but the C library. It lives in
# a subfolder of acquisition/ because the product's top-level layout is fixed (see
# docs/develop.md, "Layering").
add_library(amb_base STATIC amb_base.c)
target_include_directories(amb_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
