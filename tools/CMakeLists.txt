# SPDX-License-Identifier: MIT
# The command-line programs: one thin main each.
add_executable(skin-delaunay skin_delaunay.cpp)
target_link_libraries(skin-delaunay PRIVATE skinmesh::skin skinmesh::delaunay skinmesh::options)
add_executable(skin-alpha skin_alpha.cpp)
target_link_libraries(skin-alpha PRIVATE skinmesh::skin skinmesh::delaunay skinmesh::options)
add_executable(skin-info skin_info.cpp)
target_link_libraries(skin-info PRIVATE skinmesh::morse skinmesh::skin skinmesh::delaunay
                                        skinmesh::options)
add_executable(skin-mesh skin_mesh.cpp)
target_link_libraries(skin-mesh PRIVATE skinmesh::mesh skinmesh::skin skinmesh::delaunay
                                        skinmesh::options)
