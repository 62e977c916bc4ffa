# SPDX-License-Identifier: MIT
# skinmesh_base: general containers and helpers below every module (no geometry): a realloc
# array, a huge-page allocator, an open-addressing hash map, union-find, atomic file writing,
# and the text-field parsers the readers and the tools share.
add_library(skinmesh_base STATIC
  src/atomic_file.cpp
  src/text_fields.cpp)
add_library(skinmesh::base ALIAS skinmesh_base)
target_include_directories(skinmesh_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(skinmesh_base PRIVATE skinmesh::options)
