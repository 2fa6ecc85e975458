cmake_minimum_required(VERSION 3.20)
project(libsph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(SPH_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/sph/plugins)
# Executables find libsph in the build tree and in an install prefix.
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
set(CMAKE_INSTALL_RPATH "$ORIGIN/../lib")

option(SPH_BUILD_TESTS "Build the test suite" ON)
option(SPH_BUILD_BENCH "Build the benchmarks" ON)
# errno is never read after a math call here: without it a square root is one instruction, and loops over pairs
# with one vectorise. No result changes (every operation rounds as before).
add_compile_options(-fno-math-errno)
option(SPH_SANITIZE "Build with ASan + UBSan (scripts/sanitize.sh)" OFF)
option(SPH_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; scripts/fuzz.sh)" OFF)
# -march=native: the binaries use every instruction set of the build machine (AVX2, FMA, AVX-512 here) and run
# only on machines that have them. On the Re = 1000 cavity's restart segment it made the step 5-8 % faster
# (docs/results/performance.md, round 8). Off by default: a portable build, and the bits the documented figures
# come from (FMA contraction changes the rounding).
option(SPH_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
if(SPH_NATIVE)
  add_compile_options(-march=native)
endif()
if(SPH_SANITIZE OR SPH_FUZZ)
  # Any UBSan finding aborts (a test or fuzz run fails) instead of printing and going on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SPH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SPH_FUZZ needs clang (libFuzzer): configure with CXX=clang++ (scripts/fuzz.sh does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link) # coverage instrumentation for libFuzzer
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nanoflann REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
# hypre (BoomerAMG, the "amg" pressure preconditioner) and the MPI it is built on; Debian libhypre-dev ships no
# CMake or pkg-config file.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
# Zoltan (recursive coordinate bisection for the decomposed runs, sph/parallel/Partition.hpp); Debian
# libtrilinos-zoltan-dev ships no CMake or pkg-config file either.
find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)
find_library(ZOLTAN_LIBRARY NAMES trilinos_zoltan zoltan REQUIRED)

include(cmake/SphPlugin.cmake)
include(GNUInstallDirs)

add_subdirectory(libsph)
add_subdirectory(plugins)
add_subdirectory(apps)
if(SPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
if(SPH_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# --- installed CMake package: find_package(libsph) + sph_add_plugin() ---------------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT libsphTargets NAMESPACE sph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsph FILE libsphTargets.cmake)
configure_package_config_file(cmake/libsphConfig.cmake.in ${CMAKE_BINARY_DIR}/libsphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsph)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/libsphConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/libsphConfig.cmake ${CMAKE_BINARY_DIR}/libsphConfigVersion.cmake cmake/SphPlugin.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libsph)
