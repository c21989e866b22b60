# One target per pipeline stage; dependencies point down the pipeline only.
configure_file(core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/codt/version.hpp @ONLY)

# The schedule schema is data (configs/schema.json), embedded at build time.
file(READ ${PROJECT_SOURCE_DIR}/configs/schema.json CODT_SCHEDULE_SCHEMA)
configure_file(io/schedule_schema.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/codt/schedule_schema.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/schema.json)

add_library(codt_core INTERFACE)
target_include_directories(codt_core INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)

add_library(codt_bezier STATIC
  bezier/multi_index.cpp bezier/bernstein.cpp bezier/reference_simplex.cpp bezier/bezier_simplex.cpp
  bezier/degree_elevation.cpp bezier/lagrange.cpp bezier/jacobian_determinant.cpp)
target_link_libraries(codt_bezier PUBLIC codt_core Eigen3::Eigen)

add_library(codt_cubature STATIC cubature/gauss_jacobi.cpp cubature/cubature_rule.cpp cubature/symmetric_rules.cpp)
target_link_libraries(codt_cubature PUBLIC codt_core PRIVATE Eigen3::Eigen)

# Domain oracles. CGAL-heavy code is confined to surface_domain.cpp and boundary_tree.cpp.
add_library(codt_domain STATIC
  domain/domain.cpp domain/expression.cpp domain/polygonize.cpp domain/boundary_tree.cpp domain/point_index.cpp domain/crease_curves.cpp
  domain/surface_domain.cpp domain/implicit_domain.cpp domain/polygon_domain.cpp domain/open_domain.cpp)

# `codt check` summaries (needs the lfs estimate of the sizing module).
add_library(codt_check STATIC domain/domain_check.cpp)
target_link_libraries(codt_check PUBLIC codt_sizing nlohmann_json::nlohmann_json)
target_link_libraries(codt_domain PUBLIC codt_core PRIVATE codt_mesh CGAL::CGAL PkgConfig::MUPARSER OpenMP::OpenMP_CXX)

# Sizing fields; the CGAL-heavy lfs estimation is in lfs.cpp alone.
add_library(codt_sizing STATIC sizing/sizing_fields.cpp sizing/lfs.cpp sizing/grid_sizing.cpp sizing/sizing_factory.cpp)
target_link_libraries(codt_sizing PUBLIC codt_domain codt_io PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)

add_library(codt_mesh STATIC mesh/bezier_mesh.cpp mesh/simplex_faces.cpp)
target_link_libraries(codt_mesh PUBLIC codt_bezier)

# The proxy Delaunay triangulation (CGAL-heavy, one translation unit).
add_library(codt_proxy STATIC mesh/proxy_delaunay.cpp)
target_link_libraries(codt_proxy PUBLIC codt_domain codt_mesh PRIVATE CGAL::CGAL OpenMP::OpenMP_CXX)

# The initial mesh: Delaunay refinement to the sizing field (CGAL Mesh_3 in mesh_3_refinement.cpp alone).
add_library(codt_init STATIC init/initial_mesh.cpp init/mesh_3_refinement.cpp)
# CGAL's assertions on in Mesh_3's file, the triangulation's and kernel's (thousands, in the inner
# loops) aside: a broken crease protection throws rather than crashes (see there).
set_source_files_properties(init/mesh_3_refinement.cpp PROPERTIES COMPILE_OPTIONS -UNDEBUG COMPILE_DEFINITIONS
  "CGAL_TRIANGULATION_NO_ASSERTIONS;CGAL_TRIANGULATION_NO_PRECONDITIONS;CGAL_TRIANGULATION_NO_POSTCONDITIONS;CGAL_KERNEL_NO_ASSERTIONS;CGAL_KERNEL_NO_PRECONDITIONS;CGAL_KERNEL_NO_POSTCONDITIONS")
target_link_libraries(codt_init PUBLIC codt_domain codt_mesh codt_sizing PRIVATE CGAL::CGAL)

# The per-cubature-point math is in kernels/codt_point.h, shared with the OpenCL kernels.
add_library(codt_energy STATIC energy/element_basis.cpp energy/codt_energy.cpp energy/mesh_energy.cpp)
target_include_directories(codt_energy PUBLIC ${PROJECT_SOURCE_DIR}/kernels)
target_link_libraries(codt_energy PUBLIC codt_bezier codt_cubature codt_mesh OpenMP::OpenMP_CXX)

add_library(codt_io STATIC io/schedule.cpp io/mesh_writers.cpp io/node_orderings.cpp io/msh_reader.cpp)
target_link_libraries(codt_io PUBLIC codt_core codt_mesh codt_bezier nlohmann_json::nlohmann_json)

# The optimizer: boundary forces, L-BFGS, the stage / round driver.
add_library(codt_optimize STATIC optimize/boundary_forces.cpp optimize/lbfgs.cpp optimize/mesher.cpp optimize/sliver_flips.cpp optimize/sliver_perturbation.cpp
            optimize/validity_repair.cpp optimize/boundary_interpolation.cpp optimize/feature_fitting.cpp optimize/interior_relaxation.cpp optimize/adaptation.cpp)
target_link_libraries(codt_optimize PUBLIC codt_energy codt_proxy codt_init codt_io codt_domain PRIVATE codt_report_quality OpenMP::OpenMP_CXX)

# The report: certificates, proxy quality, Hausdorff distance.
add_library(codt_report_quality STATIC report/quality.cpp)
target_link_libraries(codt_report_quality PUBLIC codt_proxy codt_mesh codt_domain PRIVATE codt_bezier OpenMP::OpenMP_CXX)
add_library(codt_report STATIC report/report.cpp)
target_link_libraries(codt_report PUBLIC codt_optimize codt_report_quality codt_bezier codt_domain nlohmann_json::nlohmann_json)

add_library(codt_lib INTERFACE)
target_link_libraries(codt_lib INTERFACE codt_energy codt_domain codt_sizing codt_check codt_io codt_proxy codt_init codt_optimize codt_report)
