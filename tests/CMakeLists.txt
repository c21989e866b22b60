# Meshes and fields shared by the tests and the benchmark.
add_library(codt_test_support STATIC test_meshes.cpp)
target_include_directories(codt_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(codt_test_support PUBLIC codt_lib)

if(CODT_BUILD_TESTS)
  find_package(GTest REQUIRED)   # Debian libgtest-dev
  include(GoogleTest)
  function(codt_test name)
    add_executable(${name} ${name}.cpp ${ARGN})
    target_link_libraries(${name} PRIVATE codt_test_support GTest::gtest GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endfunction()
  codt_test(bezier_test)
  codt_test(cubature_test)
  codt_test(energy_test)
  codt_test(mesh_energy_test)
  add_test(NAME cli.version COMMAND codt --version)
  set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^codt [0-9]+\\.[0-9]+\\.[0-9]+")
  add_test(NAME cli.help COMMAND codt --help)
  set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "Curved Optimal Delaunay")
endif()

if(CODT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)   # Debian libbenchmark-dev
  add_executable(codt_bench bench/energy_bench.cpp)
  target_link_libraries(codt_bench PRIVATE codt_test_support benchmark::benchmark)
endif()
