cmake_minimum_required(VERSION 3.20)
project(codt VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the hot loops (energy + gradient over cubature points) are what users wait on.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(CODT_NATIVE "Tune for the building machine's CPU (-march=native)" ON)
option(CODT_BUILD_TESTS "Build the unit tests" ON)
option(CODT_BUILD_BENCHMARKS "Build the micro-benchmarks" ON)
if(CODT_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native CODT_HAS_MARCH_NATIVE)
  if(CODT_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
# Fused multiply-add where the CPU has it: results stay identical across thread counts (same code per element).
add_compile_options(-ffp-contract=fast)

# Every dependency comes from a Debian package (see scripts/setup); each is found once, here.
find_package(CGAL REQUIRED)                    # Delaunay proxy, AABB trees, Mesh_3, surface IO
find_package(Eigen3 3.3 REQUIRED NO_MODULE)    # small dense linear algebra (Lagrange <-> Bézier, Golub-Welsch)
find_package(OpenMP REQUIRED)                  # the CPU backend of the energy evaluation
find_package(CLI11 REQUIRED)                   # command line of the codt executable
find_package(nlohmann_json 3 REQUIRED)         # schedules and reports
find_package(spdlog REQUIRED)                  # progress and diagnostics
find_package(OpenCL REQUIRED)                  # the OpenCL backend (PoCL on CPUs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)   # implicit domains and sizing expressions

add_subdirectory(lib)
add_subdirectory(app)

if(CODT_BUILD_TESTS OR CODT_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
