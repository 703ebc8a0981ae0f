# aerolin: symbolic-to-C code generator for aircraft flight dynamics (top-level build).
cmake_minimum_required(VERSION 3.20)
project(aerolin VERSION 0.1.0 LANGUAGES C CXX)

# Top level, or inside a user's project (add_subdirectory): then tests, bench and the bundled
# models are off by default, and only what aerolin_add_model() needs is built (docs/cmake.md).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(AEROLIN_IS_TOP_LEVEL ON)
else()
  set(AEROLIN_IS_TOP_LEVEL OFF)
endif()
option(AEROLIN_SANITIZE "Build everything with AddressSanitizer and UBSan" OFF)
option(AEROLIN_BUILD_TESTS "Build the test suite (default: only when aerolin is the top-level project)"
       ${AEROLIN_IS_TOP_LEVEL})
option(AEROLIN_INSTALL "Install aerolin with the project (cmake --install)" ON)
include(GNUInstallDirs)
# The shared runtime's SONAME: before 1.0 every minor version may break the ABI (libaerolin_rt.so.0.1),
# from 1.0 on the major version does. aerolinConfigVersion.cmake makes the same promise.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(AEROLIN_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(AEROLIN_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
option(AEROLIN_WITH_GENERATOR "Build the generator (needs GiNaC); OFF builds the models from generated/" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra -Wpedantic)
if(AEROLIN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer harnesses (tests/fuzz): clang only. tests/fuzz/CMakeLists.txt instruments aerolin_gen with
# AEROLIN_FUZZ_COMPILE_FLAGS and links each harness with AEROLIN_FUZZ_LINK_FLAGS; pair with
# AEROLIN_SANITIZE=ON (scripts/run-fuzz.sh does) so a finding is a crash, not silent corruption.
option(AEROLIN_FUZZ "Build the libFuzzer harnesses of tests/fuzz (needs clang and libclang-rt-14-dev)" OFF)
if(AEROLIN_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AEROLIN_FUZZ needs clang: configure with CC=clang CXX=clang++ (scripts/run-fuzz.sh)")
  endif()
  set(AEROLIN_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)
  set(AEROLIN_FUZZ_LINK_FLAGS -fsanitize=fuzzer)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
# The runtime writes MATLAB .mat files through libmatio (libmatio-dev; docs/exports.md).
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(GINAC IMPORTED_TARGET ginac)
pkg_check_modules(NETTLE IMPORTED_TARGET nettle)
pkg_check_modules(LIBXML2 IMPORTED_TARGET libxml-2.0)
# SUNDIALS (CVODE, serial vectors, dense matrix and solver): the runtime's simulation, as the target
# aerolin::sundials (SUNDIALS' CMake package, which Debian's libsundials-dev ships, else the libraries
# by name); the installed aerolinConfig.cmake makes the same target for a static link of the runtime.
include(${PROJECT_SOURCE_DIR}/cmake/AerolinSundials.cmake)
aerolin_find_sundials(REQUIRED)
# OpenMP (gcc's libgomp on Debian): the runtime's envelope sweeps run their lines on every core
# (runtime/src/sweep_run.c). The flags go into aerolin.pc for a static link (AerolinInstall.cmake).
find_package(OpenMP REQUIRED COMPONENTS C)
string(REPLACE ";" " " AEROLIN_OPENMP_LINK_FLAGS "${OpenMP_C_FLAGS}")

set(AEROLIN_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/templates)
set(AEROLIN_GENERATED_DIR ${PROJECT_SOURCE_DIR}/generated)

# ---- runtime: permissive licence, no GiNaC ---------------------------------
add_subdirectory(runtime)

# ---- generator (GPL, needs GiNaC) and the command line; without them the build uses generated/
if(AEROLIN_WITH_GENERATOR AND GINAC_FOUND AND NETTLE_FOUND AND LIBXML2_FOUND)
  set(AEROLIN_HAVE_GENERATOR ON)
  add_subdirectory(generator)
  add_subdirectory(cli)
  # The name a user project gives the command (the installed package exports it so, too).
  if(NOT TARGET aerolin::aerolin)
    add_executable(aerolin::aerolin ALIAS aerolin)
  endif()
else()
  set(AEROLIN_HAVE_GENERATOR OFF)
  message(STATUS "aerolin: no generator (AEROLIN_WITH_GENERATOR=OFF, or GiNaC, nettle or libxml2 missing); building models from ${AEROLIN_GENERATED_DIR}")
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(AerolinModel)

# ---- the bundled models (the tests and the bench use them) -------------------
if(AEROLIN_IS_TOP_LEVEL OR AEROLIN_BUILD_TESTS)
  aerolin_add_model(navion MODEL models/navion.aero)
  aerolin_add_model(b747_fc2 MODEL models/b747_fc2.aero)
  aerolin_add_model(f16 MODEL models/f16.aero
                    DATA tests/data/daveml/nesc-f16/F16_aero.dml tests/data/daveml/nesc-f16/F16_prop.dml
                         tests/data/daveml/nesc-f16/F16_inertia.dml)
endif()

# ---- cmake --install: runtime, headers, templates, the CMake package, aerolin.pc -
if(AEROLIN_INSTALL)
  include(AerolinInstall)
endif()

if(AEROLIN_BUILD_TESTS)
  enable_testing()
  # The interpreter the tests hand exports and the Python module to: Debian's /usr/bin/python3, which
  # has python3-numpy and python3-scipy (a python3 first on PATH may be another one without them).
  # Tests that need numpy skip (77) without it; CI installs it (scripts/run-tests.sh).
  find_program(AEROLIN_CLIENT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH
               DOC "the python3 with numpy and scipy that the client tests run")
  if(NOT AEROLIN_CLIENT_PYTHON)
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
      set(AEROLIN_CLIENT_PYTHON ${Python3_EXECUTABLE})
    endif()
  endif()
  file(GLOB AEROLIN_TEST_DIRS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*/CMakeLists.txt)
  foreach(t ${AEROLIN_TEST_DIRS})
    get_filename_component(d ${t} DIRECTORY)
    add_subdirectory(${d})
  endforeach()
endif()
if(AEROLIN_IS_TOP_LEVEL AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
