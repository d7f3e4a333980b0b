# Google Benchmark micro-benchmarks (ctest label `bench`, not part of the default test run).
add_executable(binn_bench lattice_bench.cpp)
target_link_libraries(binn_bench PRIVATE binn::lattice binn::tools_core benchmark::benchmark)
target_compile_definitions(binn_bench PRIVATE BINN_DATA_DIR="${PROJECT_SOURCE_DIR}/bench/data/movingai")
binn_set_warnings(binn_bench)
add_test(NAME bench.lattice COMMAND binn_bench --benchmark_min_time=0.2)
set_tests_properties(bench.lattice PROPERTIES LABELS bench)

# Old-against-new A/B of the lattice engine (bench/network_ab.cpp says how to build it against another revision).
add_executable(binn_network_ab network_ab.cpp)
target_link_libraries(binn_network_ab PRIVATE binn::lattice)
binn_set_warnings(binn_network_ab)

# Reach at any distance: the issue's full-size plans with and without the far field (minutes).
add_executable(binn_reach reach.cpp)
target_link_libraries(binn_reach PRIVATE binn::lattice)
binn_set_warnings(binn_reach)

# Clearance models on generated maps against the widest path (seconds): docs/models.md.
add_executable(binn_clearance clearance.cpp)
target_link_libraries(binn_clearance PRIVATE binn::lattice)
binn_set_warnings(binn_clearance)
