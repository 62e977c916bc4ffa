# SPDX-License-Identifier: MIT
include(GoogleTest)

# Small helpers shared by the suites: seeded random generators, the independent GMP oracle.
add_library(skinmesh_test_support STATIC
  support/brute_force_regular.cpp
  support/gmp_oracle.cpp
  support/kernel_dispatch.cpp
  support/power_cell_oracle.cpp
  support/skin_oracle.cpp
  support/surface_count.cpp
  support/test_random.cpp
  support/tet_oracle.cpp
  support/z2_homology.cpp)
target_include_directories(skinmesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# tet_oracle reads the plain arrays of tet_mesh.hpp and surface_mesh.hpp (headers only): their
# include directories, not the libraries, so that the kernel's suites do not build tet/.
target_include_directories(skinmesh_test_support PRIVATE
  $<TARGET_PROPERTY:skinmesh_tet,INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:skinmesh_mesh,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(skinmesh_test_support
  PUBLIC skinmesh::kernel skinmesh::gmpxx GTest::gtest
  PRIVATE skinmesh::options)

function(skinmesh_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE skinmesh_test_support GTest::gtest_main skinmesh::options)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

skinmesh_add_test_suite(test_base
  base/test_atomic_file.cpp
  base/test_background.cpp
  base/test_flat_map.cpp
  base/test_huge_heap.cpp
  base/test_large_array.cpp
  base/test_pod_vector.cpp
  base/test_text_fields.cpp
  base/test_union_find.cpp)
target_link_libraries(test_base PRIVATE skinmesh::base)

# Kernel: tests may include the kernel's private headers (expansion arithmetic, polynomials).
skinmesh_add_test_suite(test_kernel
  kernel/test_constructions.cpp
  kernel/test_expansion.cpp
  kernel/test_lifted_expansion.cpp
  kernel/test_perturbation.cpp
  kernel/test_predicates.cpp
  kernel/test_stages.cpp
  kernel/test_triangle_intersection.cpp)
target_include_directories(test_kernel PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)

skinmesh_add_test_suite(test_delaunay
  delaunay/test_alpha_complex.cpp
  delaunay/test_alpha_oracles.cpp
  delaunay/test_brute_force_oracle.cpp
  delaunay/test_facet_marks.cpp
  delaunay/test_regular_triangulation.cpp
  delaunay/test_spatial_sort.cpp
  delaunay/test_tds.cpp)
target_link_libraries(test_delaunay PRIVATE skinmesh::delaunay)

# The tools, run as a user runs them. z2-betti is a test-only oracle beside them: the GF(2)
# Betti numbers of the library's dual complex (tools/z2_betti.cpp), reading input as they do.
add_executable(z2-betti tools/z2_betti.cpp)
target_include_directories(z2-betti PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(z2-betti PRIVATE skinmesh_tool_version skinmesh_test_support skinmesh::skin skinmesh::delaunay
                                       skinmesh::options)
add_test(NAME tools.skin_delaunay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_delaunay.sh $<TARGET_FILE:skin-delaunay>)
add_test(NAME tools.skin_alpha
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_alpha.sh $<TARGET_FILE:skin-alpha>
                 $<TARGET_FILE:z2-betti>)

skinmesh_add_test_suite(test_skin
  skin/test_molecule_alpha.cpp
  skin/test_molecule_cif.cpp
  skin/test_molecule_io.cpp
  skin/test_skin_components.cpp
  skin/test_skin_oracle.cpp
  skin/test_skin_scale.cpp
  skin/test_skin_surface.cpp
  skin/test_skin_threads.cpp
  skin/test_sphere_io.cpp)
target_link_libraries(test_skin PRIVATE skinmesh::skin skinmesh::delaunay)
# Real molecules beside the checkout (../shared/data), used when present.
target_compile_definitions(test_skin PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

skinmesh_add_test_suite(test_morse
  morse/test_critical_points.cpp
  morse/test_morse_smale.cpp
  morse/test_simplify.cpp
  support/test_surface_count.cpp)
target_link_libraries(test_morse PRIVATE skinmesh::morse skinmesh::skin skinmesh::mesh)
target_compile_definitions(test_morse PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tools.skin_info
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_info.sh $<TARGET_FILE:skin-info>
                 $<TARGET_FILE:z2-betti> $<TARGET_FILE:skin-mesh>)
add_test(NAME tools.inputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_inputs.sh $<TARGET_FILE:skin-info>)

skinmesh_add_test_suite(test_mesh
  mesh/test_determinism.cpp
  mesh/test_incidence_lists.cpp
  mesh/test_mesh_io.cpp
  mesh/test_mesh_certificate.cpp
  mesh/test_mesh_quality.cpp
  mesh/test_sample_mesher.cpp
  mesh/test_sample_mesher_inputs.cpp
  mesh/test_sweep_mesher.cpp
  mesh/test_surface_mesh.cpp)
target_link_libraries(test_mesh PRIVATE skinmesh::mesh)
target_compile_definitions(test_mesh PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tools.skin_mesh
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_mesh.sh $<TARGET_FILE:skin-mesh>)
# Every mesh format read back by meshio (python3-meshio); mesh_convert writes the variants.
add_executable(mesh_convert tools/mesh_convert.cpp)
target_link_libraries(mesh_convert PRIVATE skinmesh::mesh skinmesh::options)
add_test(NAME tools.mesh_formats
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_mesh_formats.sh
                 $<TARGET_FILE:skin-mesh> $<TARGET_FILE:mesh_convert>)
add_test(NAME tools.skin_tet
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_tet.sh $<TARGET_FILE:skin-tet>)

# Volume meshes (tet/): the writers' suite.
skinmesh_add_test_suite(test_tet
  tet/test_tet_io.cpp)
target_link_libraries(test_tet PRIVATE skinmesh::tet)
# tests/tools/tet_meshio_read.py, run by the suite where /usr/bin/python3 has meshio.
target_compile_definitions(test_tet PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The tetrahedral mesher (thesis Chapter 5) against the independent oracle of tet_oracle.hpp.
skinmesh_add_test_suite(test_tet_mesher
  tet/test_tet_oracle.cpp
  tet/test_tet_mesher.cpp
  tet/test_tet_certificate.cpp
  tet/test_refinement_queue.cpp
  tet/test_spatial_index.cpp)
target_link_libraries(test_tet_mesher PRIVATE skinmesh::tet skinmesh::mesh skinmesh::skin
                                              skinmesh::delaunay)
target_compile_definitions(test_tet_mesher PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
