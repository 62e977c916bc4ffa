# SPDX-License-Identifier: MIT
add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE skinmesh::kernel benchmark::benchmark skinmesh::options)
