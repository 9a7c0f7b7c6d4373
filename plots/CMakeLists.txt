# amb_plots: axes and pictures in C over the canvas (canvas.h). The canvas itself is one
# C++ file over OpenCV and libpng (canvas.cpp), built as the module ambkit-canvas.so and
# loaded by canvas_load.c on the first picture (scripts/cmake/modules.cmake).
file(GLOB PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(amb_plots STATIC ${PLOT_SOURCES})
target_include_directories(amb_plots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(amb_plots PUBLIC amb_base ${MATH_LIB})
ambkit_module(canvas SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/canvas.cpp
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/internal ${OpenCV_INCLUDE_DIRS}
  LIBS ${OpenCV_LIBS} PkgConfig::PNG)
