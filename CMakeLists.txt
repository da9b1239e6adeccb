cmake_minimum_required(VERSION 3.22)
project(dircon_suite VERSION 0.1.0 LANGUAGES CXX)

# Everything is built in Release unless asked otherwise: the experiments and
# the benchmarks are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DIRCON_BUILD_TESTS "Build the unit and cross-validation tests" ON)
option(DIRCON_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DIRCON_BUILD_EXAMPLES "Build the examples of examples/ (and run them as CTest tests)" ON)
option(DIRCON_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only; see scripts/fuzz.sh)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(SUNDIALS REQUIRED)
find_package(Simbody REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of configs and robot models (provenance)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# Where the robots live, so tests and examples find them from any build dir.
set(DIRCON_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/robots")
set(DIRCON_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
include(cmake/install.cmake)

if(DIRCON_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DIRCON_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(DIRCON_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
