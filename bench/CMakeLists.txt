# SPDX-License-Identifier: MIT
# One Google Benchmark program per source, linked with every module.
foreach(name
    bench_alpha
    bench_mesh
    bench_predicates
    bench_skin
    bench_spatial_sort
    bench_tet
    bench_triangulation)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE skinmesh::tet skinmesh::mesh skinmesh::morse skinmesh::skin
                                        skinmesh::delaunay skinmesh::kernel
                                        benchmark::benchmark skinmesh::options)
endforeach()
