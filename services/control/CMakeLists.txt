# binn::control — the NN + PD fine-motion controller of thesis ch. 6 and a two-link
# reference plant. Eigen only: no DDS, no I/O.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(binn_control src/controller.cpp src/two_link.cpp)
add_library(binn::control ALIAS binn_control)
target_include_directories(binn_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(binn_control PUBLIC Eigen3::Eigen)
binn_set_warnings(binn_control)
# GCC 12 reports -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen's
# vectorised kernels are inlined (a known false positive); users of Eigen get the same flag.
target_compile_options(binn_control PUBLIC -Wno-maybe-uninitialized)
