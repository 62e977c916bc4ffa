# SPDX-License-Identifier: MIT
# skinmesh_base: general containers and helpers below every module (no geometry): a realloc
# array, a huge-page allocator and the tools' huge-page heap, an open-addressing hash map,
# union-find, atomic file writing, the text-field parsers the readers and the tools share, and
# a task on a second thread.
add_library(skinmesh_base STATIC
  src/atomic_file.cpp
  src/huge_heap.cpp
  src/text_fields.cpp)
add_library(skinmesh::base ALIAS skinmesh_base)
target_include_directories(skinmesh_base PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)  # background.hpp
target_link_libraries(skinmesh_base PUBLIC Threads::Threads PRIVATE skinmesh::options)
