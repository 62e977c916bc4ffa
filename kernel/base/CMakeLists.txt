# SPDX-License-Identifier: MIT
# skinmesh_base: general containers and helpers below every module (no geometry): a realloc
# array, a huge-page allocator, an open-addressing hash map, union-find.
add_library(skinmesh_base INTERFACE)
add_library(skinmesh::base ALIAS skinmesh_base)
target_include_directories(skinmesh_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
