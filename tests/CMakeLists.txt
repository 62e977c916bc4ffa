# SPDX-License-Identifier: MIT
include(GoogleTest)

# Small helpers shared by the suites: seeded random generators, the independent GMP oracle.
add_library(skinmesh_test_support STATIC
  support/brute_force_regular.cpp
  support/gmp_oracle.cpp
  support/kernel_dispatch.cpp
  support/power_cell_oracle.cpp
  support/skin_oracle.cpp
  support/test_random.cpp
  support/z2_homology.cpp)
target_include_directories(skinmesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(skinmesh_test_support
  PUBLIC skinmesh::kernel skinmesh::gmpxx GTest::gtest
  PRIVATE skinmesh::options)

function(skinmesh_add_test_suite name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE skinmesh_test_support GTest::gtest_main skinmesh::options)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB base_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/base/*.cpp)
skinmesh_add_test_suite(test_base ${base_tests})
target_link_libraries(test_base PRIVATE skinmesh::base)

# Kernel: tests may include the kernel's private headers (expansion arithmetic, polynomials).
file(GLOB kernel_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernel/*.cpp)
skinmesh_add_test_suite(test_kernel ${kernel_tests})
target_include_directories(test_kernel PRIVATE ${PROJECT_SOURCE_DIR}/kernel/src)

file(GLOB delaunay_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/delaunay/*.cpp)
skinmesh_add_test_suite(test_delaunay ${delaunay_tests})
target_link_libraries(test_delaunay PRIVATE skinmesh::delaunay)

# The tools, run as a user runs them.
add_test(NAME tools.skin_delaunay
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_delaunay.sh $<TARGET_FILE:skin-delaunay>)
add_test(NAME tools.skin_alpha
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_alpha.sh $<TARGET_FILE:skin-alpha>)

file(GLOB skin_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/skin/*.cpp)
skinmesh_add_test_suite(test_skin ${skin_tests})
target_link_libraries(test_skin PRIVATE skinmesh::skin skinmesh::delaunay)
# Real molecules beside the checkout (../shared/data), used when present.
target_compile_definitions(test_skin PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB morse_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/morse/*.cpp)
skinmesh_add_test_suite(test_morse ${morse_tests})
target_link_libraries(test_morse PRIVATE skinmesh::morse skinmesh::skin)
target_compile_definitions(test_morse PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tools.skin_info
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_info.sh $<TARGET_FILE:skin-info>)

file(GLOB mesh_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp)
skinmesh_add_test_suite(test_mesh ${mesh_tests})
target_link_libraries(test_mesh PRIVATE skinmesh::mesh)
target_compile_definitions(test_mesh PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tools.skin_mesh
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_skin_mesh.sh $<TARGET_FILE:skin-mesh>)
