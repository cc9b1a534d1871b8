cmake_minimum_required(VERSION 3.18)
project(autobal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_CXX_STANDARD 17)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(AUTOBAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AUTOBAL_MPI "Build the MPI sweep runner" OFF)
option(AUTOBAL_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
# POSIX and BSD names (clock_gettime, strdup, mkstemp, M_PI) on glibc.
add_compile_definitions(_DEFAULT_SOURCE)
if(AUTOBAL_SANITIZE)
  # -O1, as AddressSanitizer's documentation advises: the same checks, and
  # the sanitizer run of the suite in a fraction of -O0's time
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AUTOBAL_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AUTOBAL_FUZZ needs clang: CC=clang CXX=clang++ cmake -DAUTOBAL_FUZZ=ON ...")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS CONFIG REQUIRED COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)
find_package(NLopt REQUIRED)
find_package(Ceres REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_package(OpenMP REQUIRED COMPONENTS C)
find_library(CSV_LIB csv REQUIRED)

# Debian's Ceres::ceres names the static archive; the shared library is the
# same code and keeps every binary that links the fitter small.
get_target_property(_ceres_loc Ceres::ceres IMPORTED_LOCATION_RELEASE)
if(_ceres_loc MATCHES "\\.a$")
  string(REGEX REPLACE "\\.a$" ".so" _ceres_so "${_ceres_loc}")
  if(EXISTS "${_ceres_so}")
    set_target_properties(Ceres::ceres PROPERTIES IMPORTED_LOCATION_RELEASE "${_ceres_so}")
  endif()
endif()

file(GLOB AUTOBAL_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.c src/model/*.c src/io/*.c src/solve/*.c src/output/*.c src/report/*.c
  src/diagnose/*.c src/design/*.c fit/*.c fit/*.cc)
add_library(autobal_core STATIC ${AUTOBAL_CORE_SOURCES})
target_include_directories(autobal_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autobal_core PUBLIC
  SUNDIALS::cvodes SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
  NLopt::nlopt Ceres::ceres PkgConfig::YAML PkgConfig::GSL OpenMP::OpenMP_C ${CSV_LIB} m)

# Video (issue 11): render test videos with cairo, decode and track with
# FFmpeg's libraries. A layer of its own above the core, used by the CLI.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo fontconfig)
file(GLOB AUTOBAL_VIDEO_SOURCES CONFIGURE_DEPENDS src/video/*.c)
add_library(autobal_video STATIC ${AUTOBAL_VIDEO_SOURCES})
target_include_directories(autobal_video PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(autobal_video PUBLIC autobal_core PkgConfig::LIBAV PkgConfig::CAIRO PkgConfig::GSL m)

file(GLOB AUTOBAL_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.c)
add_executable(autobal ${AUTOBAL_CLI_SOURCES})
target_include_directories(autobal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(autobal PRIVATE autobal_core autobal_video)

install(TARGETS autobal)

# The MPI sweep runner (issue 5): a separate program, so autobal itself never needs MPI.
if(AUTOBAL_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_executable(autobal-mpi-sweep src/design/mpi/mpi_sweep.c)
  target_include_directories(autobal-mpi-sweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(autobal-mpi-sweep PRIVATE autobal_core MPI::MPI_C)
  install(TARGETS autobal-mpi-sweep)
endif()

enable_testing()
add_subdirectory(tests)
if(AUTOBAL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(bench)
