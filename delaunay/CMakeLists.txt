# SPDX-License-Identifier: MIT
# skinmesh_delaunay: triangulation data structure, regular triangulation, insertion orders.
add_library(skinmesh_delaunay STATIC
  src/alpha_complex.cpp
  src/facet_marks.cpp
  src/regular_triangulation.cpp
  src/spatial_sort.cpp
  src/tds.cpp)
add_library(skinmesh::delaunay ALIAS skinmesh_delaunay)
target_include_directories(skinmesh_delaunay
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skinmesh_delaunay PUBLIC skinmesh::kernel PRIVATE skinmesh::options)
