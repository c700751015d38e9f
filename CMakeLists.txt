cmake_minimum_required(VERSION 3.25)
project(PoseMLS VERSION 0.1.0 LANGUAGES CXX)

# Release with optimisation unless the user asks otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(POSEMLS_BUILD_TESTS "Build the test suite" ON)
option(POSEMLS_BUILD_BENCH "Build the benchmark" ON)
option(POSEMLS_BUILD_GUI "Build the Qt application" ON)
option(POSEMLS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POSEMLS_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)

include(cmake/warnings.cmake)
include(cmake/precompiled_headers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMesh REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(nanoflann REQUIRED)  # k-d tree for point clouds (header-only, libnanoflann-dev)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED)

add_subdirectory(core)
if(POSEMLS_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGLWidgets OpenGL Test)
  qt_standard_project_setup()
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(POSEMLS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
