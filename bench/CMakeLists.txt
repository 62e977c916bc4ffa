# SPDX-License-Identifier: MIT
# One Google Benchmark program per bench_*.cpp, linked with every module.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE skinmesh::mesh skinmesh::morse skinmesh::skin
                                        skinmesh::delaunay skinmesh::kernel
                                        benchmark::benchmark skinmesh::options)
  # Where to look for the extra molecules in a data folder beside the checkout (when present).
  target_compile_definitions(${name} PRIVATE SKINMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
