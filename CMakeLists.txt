cmake_minimum_required(VERSION 3.18)
project(ambkit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AMBKIT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AMBKIT_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_compile_definitions(_DEFAULT_SOURCE _XOPEN_SOURCE=700)
add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
add_link_options(-Wl,--as-needed)
if(AMBKIT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
# Only the OpenCV modules the canvas draws with: linking all of opencv4.pc (imgcodecs
# brings GDAL, video, GUI, ...) costs ~140 shared libraries and a slow start of every
# ambkit run. PNG files are read and written with libpng.
find_package(OpenCV REQUIRED COMPONENTS core imgproc OPTIONAL_COMPONENTS freetype)
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET nettle)   # SHA-256 of the report pages' inputs
pkg_check_modules(COMEDI IMPORTED_TARGET comedilib)

find_path(SUITESPARSE_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIB cholmod REQUIRED)
find_library(UMFPACK_LIB umfpack REQUIRED)
find_library(KLU_LIB klu REQUIRED)
find_library(SSCONFIG_LIB suitesparseconfig REQUIRED)
find_library(LAPACKE_LIB lapacke REQUIRED)
find_library(LAPACK_LIB lapack REQUIRED)
find_library(BLAS_LIB NAMES openblas blas REQUIRED)
find_library(ARPACK_LIB arpack REQUIRED)
find_library(MATH_LIB m)

# Dense (LAPACK, what balance/ needs) and sparse + dense (SuiteSparse, ARPACK: ident/).
add_library(amb_lapack INTERFACE)
target_link_libraries(amb_lapack INTERFACE ${LAPACKE_LIB} ${LAPACK_LIB} ${BLAS_LIB} ${MATH_LIB})
add_library(amb_linalg INTERFACE)
target_include_directories(amb_linalg INTERFACE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(amb_linalg INTERFACE ${KLU_LIB} ${UMFPACK_LIB} ${CHOLMOD_LIB} ${SSCONFIG_LIB}
  ${ARPACK_LIB} amb_lapack)

enable_testing()
include(scripts/cmake/modules.cmake)   # ambkit_module(): OpenCV and matio, loaded on demand

add_subdirectory(acquisition)
add_subdirectory(ident)
add_subdirectory(balance)
add_subdirectory(plots)
add_subdirectory(src)
add_subdirectory(tests)

# Installing: cmake --install, man pages and bash completion from the help texts, the
# version header, cpack -G DEB.
include(scripts/cmake/install.cmake)
