# binn::lattice — the neural lattice engine. Pure C++: no DDS, no Box2D, no I/O.
add_library(binn_lattice
  src/shape.cpp
  src/neighbourhood.cpp
  src/model.cpp
  src/network.cpp
  src/network_masks.cpp
  src/network_far.cpp
  src/rkf45.cpp
  src/planner.cpp
  src/presolve.cpp
  src/dijkstra.cpp
  src/scene.cpp
  src/cspace.cpp
  src/arm.cpp
  src/coordination.cpp
  src/threads.cpp
  src/isa.cpp
  src/network_kernels_x86_64.cpp
)
# The step kernels once per instruction-set level, chosen at run time (docs/portability.md).
# The rest of the engine is built for the x86-64 baseline (or -march=native, BINN_NATIVE).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(binn_lattice PRIVATE src/network_kernels_v3.cpp src/network_kernels_v4.cpp)
  target_compile_definitions(binn_lattice PRIVATE BINN_KERNELS_X86=1)
  if(NOT BINN_NATIVE)
    set_source_files_properties(src/network_kernels_v3.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3")
    set_source_files_properties(src/network_kernels_v4.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v4")
  endif()
else()
  target_compile_definitions(binn_lattice PRIVATE BINN_KERNELS_X86=0)
endif()
add_library(binn::lattice ALIAS binn_lattice)
target_include_directories(binn_lattice PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(binn_lattice PRIVATE OpenMP::OpenMP_CXX)
# -ffp-contract=off: no a*b+c fused into an FMA where the source does not ask for one, so every
# kernel level (and every CPU) computes the same landscape bit for bit (docs/portability.md).
set_source_files_properties(src/isa.cpp PROPERTIES COMPILE_DEFINITIONS BINN_VERSION="${PROJECT_VERSION}")
target_compile_options(binn_lattice PRIVATE -O3 -fno-math-errno -ffp-contract=off)
binn_set_warnings(binn_lattice)
