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
  codt_test(domain_test)
  target_compile_definitions(domain_test PRIVATE CODT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  codt_test(sizing_test)
  codt_test(schedule_test)
  codt_test(curved_mesh_test)
  codt_test(init_test)
  target_compile_definitions(init_test PRIVATE CODT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

  # Bad input: one line on stderr, exit status 2, no file written (tests/cli/expect_failure.sh).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(bad ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
  add_test(NAME bad_input.setup COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/make_bad_inputs.py ${bad})
  set_tests_properties(bad_input.setup PROPERTIES FIXTURES_SETUP bad_inputs)
  function(codt_bad_input name regex)
    add_test(NAME bad_input.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure.sh 2 "${regex}" $<TARGET_FILE:codt> ${ARGN})
    set_tests_properties(bad_input.${name} PROPERTIES FIXTURES_REQUIRED bad_inputs PASS_REGULAR_EXPRESSION "^ok: ")
  endfunction()
  set(ball --box -1.5,-1.5,-1.5,1.5,1.5,1.5)
  codt_bad_input(missing_file "missing.off: no such file" check ${bad}/missing.off)
  codt_bad_input(unknown_extension "unknown extension '.xyz'" check ${bad}/unknown.xyz)
  codt_bad_input(empty_file "the file is empty" check ${bad}/empty.off)
  codt_bad_input(truncated_binary_stl "truncated binary STL: the header announces 10 triangles" check ${bad}/truncated.stl)
  codt_bad_input(garbage_bytes "garbage.off: cannot read it as off" check ${bad}/garbage.off)
  codt_bad_input(nan_coordinate "nan.off:3: non-finite coordinate 'nan'" check ${bad}/nan.off)
  codt_bad_input(infinite_coordinate "inf.stl: vertex [0-9]+ has a non-finite coordinate" check ${bad}/inf.stl)
  codt_bad_input(face_names_missing_vertex "face 3 names vertex 7 but there are only 4 vertices" check ${bad}/missing_vertex.off)
  codt_bad_input(open_surface "open surface: the edge .* has a single face" check ${bad}/open.off)
  codt_bad_input(self_intersecting "self-intersecting surface: [0-9]+ pairs of faces intersect" check ${bad}/self_intersecting.off)
  codt_bad_input(nonmanifold_edge "non-manifold edge .* shared by 4 faces" check ${bad}/nonmanifold.off)
  codt_bad_input(nonmanifold_vertex "non-manifold vertex \\(0, 0, 0\\): its faces make more than one fan" check ${bad}/nonmanifold_vertex.off)
  codt_bad_input(zero_volume "encloses no volume|self-intersecting" check ${bad}/flat.off)
  codt_bad_input(degenerate_face "degenerate face 3" check ${bad}/degenerate.off)
  # A 2 x 2 x 2e-6 sheet at 200 vertices (elements about 0.2): refused at once; it made Mesh_3 stall in
  # every mode for 4 minutes and ended 'internal error' (exit 3).
  codt_bad_input(too_thin_sheet "the domain is too thin for 200 vertices: its mean thickness \\(2 volume / area\\), 2e-06, is [0-9.e-]+ of the element size"
                 mesh ${bad}/sheet.off --vertices 200)
  codt_bad_input(self_crossing_loop "the boundary crosses itself" check ${bad}/crossing.xy)
  codt_bad_input(expression_syntax "--implicit: cannot parse .* at column 5" check --implicit "x^2+" ${ball})
  codt_bad_input(unknown_variable "--implicit: cannot parse .*w.* at column 5" check --implicit "x^2+w" ${ball})
  codt_bad_input(unknown_function "--implicit: cannot parse .*foo.* at column 1" check --implicit "foo(x)" ${ball})
  codt_bad_input(z_in_2d "z is not defined in a 2D domain" check --implicit "x^2+z^2-1" --box -2,-2,2,2)
  codt_bad_input(box_min_above_max "min must be below max on every axis \\(axis x" check --implicit "x^2+y^2+z^2-1" --box 2,-2,-2,-2,2,2)
  codt_bad_input(box_wrong_count "expected 4 numbers .* or 6 .* got 3" check --implicit "x^2+y^2-1" --box 1,2,3)
  codt_bad_input(empty_domain "the domain is empty" check --implicit "x^2+y^2+z^2+1" ${ball})
  codt_bad_input(domain_reaches_box "reaches the box" check --implicit "x^2+y^2+z^2-4" ${ball})
  codt_bad_input(nonfinite_expression "is not finite at" check --implicit "sqrt(x)-1" ${ball})

  # Every surface format, and surfaces of several components (tests/cli/make_format_inputs.py).
  set(formats ${CMAKE_CURRENT_BINARY_DIR}/format_inputs)
  add_test(NAME formats.setup COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/make_format_inputs.py
                                      ${PROJECT_SOURCE_DIR}/data ${formats})
  set_tests_properties(formats.setup PROPERTIES FIXTURES_SETUP format_inputs)
  function(codt_check_output name regex)
    add_test(NAME check.${name} COMMAND codt check ${ARGN})
    set_tests_properties(check.${name} PROPERTIES FIXTURES_REQUIRED format_inputs PASS_REGULAR_EXPRESSION "${regex}")
  endfunction()
  foreach(file torus_binary.stl torus_ascii.stl torus.obj torus.ply)
    codt_check_output(${file} "volume +2\\.3986" ${formats}/${file})  # the volume of data/torus.off
  endforeach()
  codt_check_output(cube_with_cavity "volume +0\\.875\n.*\ncomponents +2" ${formats}/cube_with_cavity.off)
  codt_check_output(two_cubes "volume +2\n.*\ncomponents +2" ${formats}/two_cubes.off)
  codt_check_output(cube_spare_vertices "8 / 12 \\(3 unused vertices left out\\)(.*\n)+volume +8\n" ${formats}/cube_spare_vertices.off)

  # codt mesh, end to end (tests/cli/mesh_checks.sh).
  set(mesh_checks ${CMAKE_CURRENT_SOURCE_DIR}/cli/mesh_checks.sh)
  foreach(check determinism interrupt readers curved_readers report_gmsh report_manifold corner_fitting feature_return warnings special_outputs)
    add_test(NAME mesh.${check} COMMAND bash ${mesh_checks} ${check} $<TARGET_FILE:codt>)
    set_tests_properties(mesh.${check} PROPERTIES PASS_REGULAR_EXPRESSION "ok: ${check}")
  endforeach()
  set(configs ${PROJECT_SOURCE_DIR}/configs)
  set(sphere_input --implicit "x^2+y^2+z^2-1" --box -1.2,-1.2,-1.2,1.2,1.2,1.2)
  function(codt_config name)
    add_test(NAME config.${name} COMMAND bash ${mesh_checks} config $<TARGET_FILE:codt> ${ARGN})
    set_tests_properties(config.${name} PROPERTIES PASS_REGULAR_EXPRESSION "ok: config")
  endfunction()
  # The default run (the unit sphere, 1000 vertices, orders 1 then 3): certified, valid for Gmsh too, and
  # fitting the sphere within 0.005 % of the diagonal (0.0017 % for Gmsh's own order-3 curving), with a
  # smallest scaled Jacobian of at least 0.1 (0.021 before raise_jacobian_below; Gmsh's: 0.183).
  codt_config(default ${configs}/default.json
              -- "r['order'] == 3 and r['hausdorff']['two_sided_pct'] < 0.005 and r['jacobian']['min_scaled'] >= 0.1")
  codt_config(linear ${configs}/linear.json ${sphere_input})
  # A linear end cut short (one round) on CGAL's prim.off cube: its short-edge collapses are judged where
  # the vertices stay (a linear end does not move them onto the domain); judged at their closest points of
  # the domain, one left a tetrahedron inverted at 1000 vertices (exit 4), and inside out at 200, a collapse
  # with no flip after it left the Bézier mesh on the connectivity before it (exit 3, "not a corner").
  foreach(case "cube_spare_vertices;1000" "cube_inside_out;200")
    list(GET case 0 name)
    list(GET case 1 count)
    codt_config(linear_one_round_${name}_${count} ${configs}/linear.json ${formats}/${name}.off --vertices ${count} --set stages.0.max_rounds=1)
    set_tests_properties(config.linear_one_round_${name}_${count} PROPERTIES FIXTURES_REQUIRED format_inputs)
  endforeach()
  # CGAL's box of 1.98 x 0.55 x 1.90 at 300 vertices: its four 0.55 edges are shorter than twice the size
  # and were left unprotected, and the curved faces beside them rounded them off (0.0025 % of the diagonal,
  # crease Hausdorff the same, where CGAL Mesh_3's linear mesh is exact); a short crease between protected
  # ones is protected, and the mesh is exact. About 160 s.
  codt_config(box_short_edges ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/horizons-domain.off --vertices 300 --
              "r['initial_mesh']['protected_creases'] == 12 and r['features']['crease_hausdorff_pct'] < 1e-6 and r['hausdorff']['two_sided_pct'] < 1e-6")
  # The sphere at 1000 vertices: the paper's Fig. 3 figures (min dihedral >= 24.75, max <= 141, none under 20 deg).
  codt_config(sphere ${configs}/sphere.json ${sphere_input}
              -- "r['quality']['min_dihedral_deg'] >= 24.75 and r['quality']['max_dihedral_deg'] <= 141 and r['quality']['elements_below_20_deg'] == 0 and r['hausdorff']['two_sided_pct'] < 0.5 and 900 <= r['vertices'] <= 1100")
  # The elephant at 1000 vertices, orders 1 then 3: it keeps its thin parts (the coverage refinement; before
  # it, 723 vertices and 3.6 % at order 1), and every element is certified, and valid for Gmsh too.
  codt_config(elephant ${configs}/elephant.json ${PROJECT_SOURCE_DIR}/data/cgal/elephant.off
              -- "r['order'] == 3 and r['vertices'] >= 900 and r['hausdorff']['two_sided_pct'] < 3")
  # The adaptation on the torus: the second run is the boundary-graded one, the others refine, and where
  # the refinements end one run uses the local feature size; replayed run by run (tests/cli/adaptation_rule.py),
  # the rule (closer, the least dihedral angle at least 10 deg or the kept run's, no more elements
  # uncertified) keeps the run the report names, and the runs end at the budget or where the rule says.
  codt_config(adaptation_torus ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/torus.off --vertices 300 --set boundary.adapt_runs=4 --
              "__import__('runpy').run_path('${CMAKE_CURRENT_SOURCE_DIR}/cli/adaptation_rule.py')['follows_rule'](r['adaptation'], 300) and 3 <= len(r['adaptation']['runs']) <= 4")
  # Real models with the default schedule at 1000 vertices, order 3 (issue 10's command): certified, Gmsh-
  # valid, within 10 % of the budget, the boundary with the model's topology, and fits held where they
  # stand. Since the report samples the domain's side at every input facet (report::DomainSampling::facets),
  # with the same meshes as below: elephant 0.2677 %, 5.0x under CGAL Mesh_3's linear 1.339 % measured so,
  # blobby 0.0825 % (linear 0.601 %), fandisk 0.1065 % (2.010 %), bunny00 0.1824 % (0.908 %: 4.98x). On random
  # domain samples before (elephant 0.2495 %, under a quarter of CGAL Mesh_3's linear 1.181 %, blobby 0.069 %, fandisk 0.0912 %
  # and crease 0.165 % from its feature-fitting run where that run is kept (0.1311 % otherwise, below), bunny00 0.176 %; least dihedral 12.9, 25.3, 19.9, 15.8 deg;
  # before the adaptation tried the feature fitting: fandisk 0.131 %, crease 0.237 %, 20.8 deg; before the boundary
  # vertices were projected before the final slivers' steps and the adaptation tried the graded field:
  # elephant 0.289 %, blobby 0.067 %, fandisk 0.124 %, 14.6, 25.1, 18.7 deg; before the short edges of needles collapsed: elephant 0.293 %
  # and 14.7 deg, bunny00 0.154 % and 13.7 deg; before the insertions' end was kept only near
  # them where that ends closer: elephant 0.296 %, blobby 0.066 % and 24.8 deg; before the vertices inserted where the curved boundary ends farthest: elephant 0.317 %,
  # blobby 0.077 %, fandisk 0.155 %, bunny00 0.199 %, 13.6, 25.4, 18.7, 14.4 deg; before flat caps went with their lone apex: elephant 0.306 % and 14.7 deg, bunny00
  # 0.210 % and 18.3 deg; before the adaptation went on past its second run: blobby 0.078 %, bunny00 0.369 % and
  # 12.6 deg; before the two-face tetrahedra were flipped apart where a flip does it without a vertex
  # and the untangling moved inner vertices: elephant 0.347 %, bunny00 0.224 % at this seed, but 0.350 % and
  # 0.507 % at seed 2, against 0.361 % and 0.203 % now); before the splits were held to
  # parts that can be curved: elephant 0.382 % and 10.2 deg, bunny00 0.204 %; before the adaptation's second
  # run: blobby 0.089 %, bunny00 0.457 %; before the Mesh_3 initial mesh and the centroid rescue: 2.35 %, 0.13 %, 0.67 %, 5.3 %;
  # before the splits of two-face tetrahedra and the untangling: elephant 0.430 %, bunny00 0.661 %).
  # Each crease of the input (60 degrees) has a mesh edge along it within the crease-to-mesh bound, and
  # the two-sided crease Hausdorff is within its bound where one is set (fandisk 0.165 %).
  # fandisk's figure depends on the machine the -march=native build runs on: its feature-fitting run
  # (the adaptation's last) folds at a protected crease on an AMD EPYC (AVX2) build of the same commit
  # (0.160 %, 3.5 deg), is not kept, and the run ends at 0.1311 % (crease 0.237 %, 20.8 deg: 14.8x under the
  # linear mesh's 1.944 %), against 0.0912 % where that run was kept; its bound holds both.
  # Since the vertices Mesh_3 put on the protected creases and corners go back onto them at the end
  # (boundary.return_to_features): fandisk 0.1208 %, crease 0.128 %, 15.4 deg, from its graded run (its
  # feature-fitting run's 0.1065 % and 19.95 deg before; the least angle's bound is 12 deg, under which
  # issue 10 asks 10); elephant, blobby, bunny00 protect no crease and are unchanged. Since a short crease
  # between protected ones is protected too (34 creases, was 18): fandisk 0.1385 %, crease 0.175 %, 18.9
  # deg, from its local-feature-size run.
  # The adaptation's runs follow its rule (tests/cli/adaptation_rule.py), the softer-fitting run included
  # where the kept run dropped over 5 % of the budget.
  set(model_check "900 <= r['vertices'] <= 1100 and r['topology_matches'] and r['order'] == 3 and __import__('runpy').run_path('${CMAKE_CURRENT_SOURCE_DIR}/cli/adaptation_rule.py')['follows_rule'](r['adaptation'], 1000)")
  # model:Hausdorff % bound:crease-to-mesh % bound:crease Hausdorff % bound (-1: none):least proxy dihedral angle (deg)
  foreach(bound elephant:0.295:0.8:1.0:12 blobby:0.1:0:0:20 fandisk:0.15:0.3:0.25:12 bunny00:0.22:0:-1:10)
    string(REPLACE ":" ";" fields ${bound})
    list(GET fields 0 model)
    list(GET fields 1 limit)
    list(GET fields 2 crease_to_mesh_limit)
    list(GET fields 3 crease_limit)
    list(GET fields 4 dihedral_limit)
    codt_config(model_${model} ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/${model}.off --vertices 1000 --
                "${model_check} and r['hausdorff']['two_sided_pct'] < ${limit} and r['features']['crease_to_mesh_pct'] <= ${crease_to_mesh_limit} and (${crease_limit} < 0 or r['features']['crease_hausdorff_pct'] <= ${crease_limit}) and r['quality']['min_dihedral_deg'] >= ${dihedral_limit}")
    set_tests_properties(config.model_${model} PROPERTIES LABELS models)  # 11-35 min each in the group: CI runs it
  endforeach()
  # CGAL's homer at 1000 vertices, default schedule: its first run's restricted boundary has edges on four
  # faces where parts touch across gaps narrower than the elements (Euler characteristic 1 against the
  # model's 2, 13 such edges, a pinched vertex, 1.608 %, and 1 element uncertified); the mended run that
  # this brings (boundary.adapt_mend) keeps the topology, and the runs after it mend too: 0.4252 % from its
  # local-feature-size run, 11.3 deg, against 0.901 % unmended and CGAL Mesh_3's linear 0.893 %. The bound is
  # the linear mesh's, not 0.425 %: the runs before the kept one end at 0.713-0.860 %, and which run wins may
  # change with the machine the -march=native build runs on (as fandisk's does, above). 12.5 min on 1 thread.
  codt_config(model_homer ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/homer.off --vertices 1000 --
              "${model_check} and r['hausdorff']['two_sided_pct'] < 0.85 and r['boundary_topology']['non_manifold_edges'] == 0 and r['boundary_topology']['non_manifold_vertices'] == 0 and r['adaptation']['runs'][r['adaptation']['kept_run'] - 1]['mended'] and r['quality']['min_dihedral_deg'] >= 10")
  set_tests_properties(config.model_homer PROPERTIES LABELS models)
  # CGAL's triceratops at 1000 vertices, default schedule: its local-feature-size run fits at 0.5106 % with
  # four edges on four faces at its horns (its components and Euler characteristic the model's), and is
  # passed over for them where the graded run (1.734 %) keeps the topology; made again mended (the rule's
  # retry) it fits at 0.3907 %, a sphere, 11.7 deg, and is written (CGAL Mesh_3's linear mesh 4.754 %:
  # 12.2x). The bound is the retry's margin over the unmended 0.51 %; the written run must be mended.
  codt_config(model_triceratops ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/triceratops.off --vertices 1000 --
              "${model_check} and r['hausdorff']['two_sided_pct'] < 0.48 and r['boundary_topology']['non_manifold_edges'] == 0 and r['adaptation']['runs'][r['adaptation']['kept_run'] - 1]['mended'] and r['quality']['min_dihedral_deg'] >= 10")
  set_tests_properties(config.model_triceratops PROPERTIES LABELS models)
  # The elephant schedule's check (under 3 %) is weaker than model_elephant's: in the `long` group, out of
  # CI's 90 minutes, as the CAD part below.
  set_tests_properties(config.elephant PROPERTIES LABELS long)
  # A CAD part (genus 9) whose short closed creases around its holes are left unprotected at this budget:
  # Mesh_3's manifold refinement spun on for good there (stopped after 20 min); it now stops past its
  # intersection limit and runs again without the manifold criterion, and the run completes certified.
  codt_config(stalled_refinement ${configs}/linear.json ${PROJECT_SOURCE_DIR}/data/cgal/couplingdown.off --vertices 1000 --threads 1 --
              "r['initial_mesh']['surface_refinement'] == 'not manifold' and 900 <= r['vertices'] <= 1200")
  # CGAL's part.off, whose bounding box's center lies on a face (its mid-plane holds a face): Mesh_3's own
  # initial points, rays shot from that center, all crossed there, and the refinement put 2302 of 2631
  # vertices within 1e-3 of it at every scale (300 asked, 12 refinements, 1 min 44 s). Its surface
  # seeds now start it: about 300 vertices, the domain kept, in seconds.
  codt_config(center_on_surface ${configs}/linear.json ${PROJECT_SOURCE_DIR}/data/cgal/part.off --vertices 300 --threads 1 --
              "270 <= r['initial_mesh']['vertices'] <= 330 and r['initial_mesh']['keeps_domain'] and 270 <= r['vertices'] <= 330")
  # OpenCASCADE's shape.stl (occt-misc), a CAD part with 15 creases: the manifold refinement reached its
  # 12 000-vertex cap at 1x to 4x the budget's scale, the lfs term was relaxed in vain, and the count
  # ended at 1438 of 1000 when the refinements ran out. A count held at the cap in the manifold mode
  # now switches to the mode without the manifold criterion first.
  codt_config(cap_held_manifold ${configs}/linear.json /usr/share/opencascade/data/stl/shape.stl --vertices 1000 --threads 1 --
              "900 <= r['initial_mesh']['vertices'] <= 1100 and r['initial_mesh']['surface_refinement'] == 'not manifold'")
  # CGAL's block with 133 tunnels at a budget of 30 vertices: with the manifold criterion (no crease to
  # protect) Mesh_3 reached its cap of 2300 vertices at every scale and the run ended 'internal error'
  # (exit 3); the count held so in the first mode now gives way to the mode without the criterion: 83
  # vertices in the initial mesh (78 at the end), the tunnels lost (the warnings say so), exit 0. About 25 s.
  codt_config(budget_under_held_count ${configs}/linear.json ${PROJECT_SOURCE_DIR}/data/cgal/cheese.off --vertices 30 --threads 1 --
              "r['initial_mesh']['surface_refinement'] == 'not manifold' and r['vertices'] < 300")
  # The same part with the default schedule, order 3: the adaptation's fourth initial mesh made Mesh_3 fail
  # ("already inserted on surface", and dump-bug files in the working directory); that mode now gives way
  # to the next one and the run completes, certified, within 10 % of the budget. Its fit (1.84 %) is no
  # better than CGAL Mesh_3's linear mesh (1.90 %) and the boundary loses three of its nine handles:
  # held here so that it does not get worse, not as a target; 21-33 min in CI's group, which with it ran past
  # CI's 90 minutes (43fab95): in the `long` group (scripts/test -L long).
  codt_config(model_couplingdown ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/couplingdown.off --vertices 1000 --
              "900 <= r['vertices'] <= 1100 and r['order'] == 3 and r['hausdorff']['two_sided_pct'] < 2.5 and not __import__('glob').glob('dump-bug*')")
  set_tests_properties(config.model_couplingdown PROPERTIES LABELS long)
  # The same rotor at 300 vertices, one run (elements about 20 % of the diagonal): as lambda rose to 1000 the
  # fitting force tore the whole mesh apart round after round (order 3: 257 vertices to 0, and the run ended
  # with "no simplex ... inside the domain", exit 2, as if the input were bad; this straight run: 5 left). A
  # stage whose updates drop over 5 % of the vertices it started with now ends there: 271 vertices. 20 s.
  codt_config(vertex_loss ${configs}/linear.json ${PROJECT_SOURCE_DIR}/data/cgal/rotor_small.off --vertices 300 --threads 1
              --set stages.0.lambda_end=1000 --set boundary.adapt=false --
              "r['compaction']['stages_ended'] == 1 and r['termination'] == 'vertices lost' and r['vertices'] >= 240")
  # dino's claws at the local-feature-size sizing graded gently (K 0.1), 500 vertices, one run: the curved
  # end's move of the boundary vertices onto the domain turned over tetrahedra of a small cluster at a claw
  # tip, and the repair cannot mend an element whose straight tetrahedron (its reference) is turned: 4
  # elements invalid, exit 4. Those vertices now stay where they were. About 70 s.
  codt_config(lfs_claw_tips_certified ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/dino.off --vertices 500 --threads 2
              --set "sizing.kind=\"lfs\"" --set sizing.lipschitz=0.1 --set boundary.adapt=false --
              "r['order'] == 3 and r['jacobian']['invalid_elements'] == 0 and r['jacobian']['uncertain_elements'] == 0")
  # CGAL's rotor_small, blades 1.4 % of the diagonal thick against elements of about 13 %: at lambda 1000
  # the fitting force tore its blades off (297 vertices dropped, 774 left) and every run of the adaptation
  # ended at 17.9-20.0 %, 0.53x CGAL Mesh_3's linear 10.23 %; the softer-fitting run (lambda at most 30),
  # made last, was kept: 2.605 %, 1034 vertices, 5.3 deg; made second, on the first run's sizing, with
  # every later run as soft, a refinement of it is kept: 2.174 %, 1080 vertices, 5.7 deg, 4.7x under the
  # linear mesh (its boundary still not of the rotor's topology). 40 min on 1 thread: in the `long` group.
  codt_config(model_rotor_small ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/rotor_small.off --vertices 1000 --
              "900 <= r['vertices'] <= 1100 and r['order'] == 3 and r['hausdorff']['two_sided_pct'] < 2.5 and __import__('runpy').run_path('${CMAKE_CURRENT_SOURCE_DIR}/cli/adaptation_rule.py')['follows_rule'](r['adaptation'], 1000) and r['adaptation']['runs'][r['adaptation']['kept_run'] - 1]['lambda_cap'] == 30")
  set_tests_properties(config.model_rotor_small PROPERTIES LABELS long)
  # Issue 10's 10 000-vertex point: elephant, default schedule, order 3, within 0.1 % of the diagonal, certified,
  # Gmsh-valid, with its topology (0.0837 % and 17.0 deg by the report's facet samples on 3429a99, against 0.347 % for
  # CGAL Mesh_3's linear mesh). 35 to 85 minutes on 2 cores (5128 s beside other work): its own group, `long`, which CI's 90 minutes leave out
  # (scripts/test -L long runs it).
  codt_config(model_elephant_10k ${configs}/default.json ${PROJECT_SOURCE_DIR}/data/cgal/elephant.off --vertices 10000 --
              "9000 <= r['vertices'] <= 11000 and r['order'] == 3 and r['topology_matches'] and r['hausdorff']['two_sided_pct'] <= 0.1")
  set_tests_properties(config.model_elephant_10k PROPERTIES LABELS long TIMEOUT 10800)
  # ctest starts the longest tests first (seconds measured two at a time on 2 cores: the models in CI's
  # group on 43fab95, the others in the suite on d99560f), so that both slots end together on a clean
  # clone, which has no timings of its own yet.
  foreach(cost config.model_bunny00:2076 config.model_elephant:1840 config.model_fandisk:1696 config.model_blobby:1346
               config.adaptation_torus:273 mesh.curved_readers:243 config.stalled_refinement:173 config.default:109)
    string(REPLACE ":" ";" fields ${cost})
    list(GET fields 0 test)
    list(GET fields 1 seconds)
    set_tests_properties(${test} PROPERTIES COST ${seconds})
  endforeach()
  codt_config(blob2d ${configs}/blob2d.json ${PROJECT_SOURCE_DIR}/data/blob.xy
              -- "r['quality']['min_angle_deg'] >= 25 and r['hausdorff']['two_sided_pct'] < 1")
  add_test(NAME mesh.curved_blob COMMAND bash ${mesh_checks} curved_blob $<TARGET_FILE:codt> ${configs}/blob2d.json)
  set_tests_properties(mesh.curved_blob PROPERTIES PASS_REGULAR_EXPRESSION "ok: curved_blob")
  codt_bad_input(mesh_unknown_schedule_key "unknown schedule key 'vertice' \\(did you mean 'vertices'\\?\\)" mesh --set vertice=10)
  codt_bad_input(mesh_missing_schedule "nope.json: cannot open the schedule" mesh -s ${bad}/nope.json)
  add_test(NAME schedule.describe COMMAND codt schedule --describe)
  set_tests_properties(schedule.describe PROPERTIES PASS_REGULAR_EXPRESSION "stages.N.lambda_end")

  # codt check on reference shapes (extracted by scripts/fetch_reference_shapes).
  add_test(NAME check.elephant COMMAND codt check --json ${PROJECT_SOURCE_DIR}/data/cgal/elephant.off)
  set_tests_properties(check.elephant PROPERTIES PASS_REGULAR_EXPRESSION "\"closed\": true.*\"self_intersections\": 0")
  add_test(NAME check.fandisk COMMAND codt check ${PROJECT_SOURCE_DIR}/data/cgal/fandisk.off)
  set_tests_properties(check.fandisk PROPERTIES PASS_REGULAR_EXPRESSION "sharp features +[1-9][0-9]+ sharp edges")
  add_test(NAME check.implicit_sphere_volume COMMAND codt check --implicit "x^2+y^2+z^2-1" ${ball})
  set_tests_properties(check.implicit_sphere_volume PROPERTIES PASS_REGULAR_EXPRESSION "volume +4\\.1(7[3-9]|8)")
  add_test(NAME cli.version COMMAND codt --version)
  set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^codt [0-9]+\\.[0-9]+\\.[0-9]+")
  add_test(NAME cli.help COMMAND codt --help)
  set_tests_properties(cli.help PROPERTIES PASS_REGULAR_EXPRESSION "Curved Optimal Delaunay")
endif()

option(CODT_BUILD_CGAL_COMPARISON "Build CGAL's ODT + exudation pipeline for scripts/bench (slow to compile)" OFF)
if(CODT_BUILD_CGAL_COMPARISON)
  add_executable(cgal_odt_sphere bench/cgal_odt_sphere.cpp)
  target_link_libraries(cgal_odt_sphere PRIVATE CGAL::CGAL)
  add_executable(cgal_mesh_3_linear bench/cgal_mesh_3_linear.cpp)
  target_link_libraries(cgal_mesh_3_linear PRIVATE CGAL::CGAL)
endif()

if(CODT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)   # Debian libbenchmark-dev
  add_executable(codt_bench bench/energy_bench.cpp)
  target_link_libraries(codt_bench PRIVATE codt_test_support benchmark::benchmark)
endif()
