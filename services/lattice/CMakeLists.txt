# binn::lattice — the neural lattice engine. Pure C++: no DDS, no Box2D, no I/O.
add_library(binn_lattice
  src/shape.cpp
  src/neighbourhood.cpp
  src/model.cpp
  src/network.cpp
  src/rkf45.cpp
  src/planner.cpp
  src/dijkstra.cpp
  src/scene.cpp
  src/cspace.cpp
  src/arm.cpp
  src/coordination.cpp
  src/threads.cpp
)
add_library(binn::lattice ALIAS binn_lattice)
target_include_directories(binn_lattice PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(binn_lattice PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(binn_lattice PRIVATE -O3 -fno-math-errno)
binn_set_warnings(binn_lattice)
