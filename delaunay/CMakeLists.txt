# SPDX-License-Identifier: MIT
# skinmesh_delaunay: triangulation data structure, regular triangulation, insertion orders.
file(GLOB delaunay_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(skinmesh_delaunay STATIC ${delaunay_sources})
add_library(skinmesh::delaunay ALIAS skinmesh_delaunay)
target_include_directories(skinmesh_delaunay
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skinmesh_delaunay PUBLIC skinmesh::kernel PRIVATE skinmesh::options)
