include(GoogleTest)
set(BINN_DATA_DIR ${PROJECT_SOURCE_DIR}/bench/data/movingai)

# Engine tests: binn::lattice only (no DDS, no I/O besides test data).
add_executable(binn_unit_tests
  unit/shape_test.cpp
  unit/neighbourhood_test.cpp
  unit/model_test.cpp
  unit/network_test.cpp
  unit/far_field_test.cpp
  unit/planner_test.cpp
  unit/presolve_test.cpp
  unit/movingai_test.cpp
  unit/occupancy_map_test.cpp
  unit/simulation_test.cpp
  unit/cspace_test.cpp
  unit/holonomic_test.cpp
  unit/car_test.cpp
  unit/scenario_test.cpp
  unit/run_pictures_test.cpp
  unit/arm_world_test.cpp
  unit/coordination_test.cpp
  unit/files_test.cpp
  unit/reproduction_test.cpp
  unit/statistics_test.cpp
  unit/isa_test.cpp
)
target_link_libraries(binn_unit_tests PRIVATE binn::lattice binn::world binn::control binn::tools_core PkgConfig::CAIRO GTest::gtest_main OpenMP::OpenMP_CXX)
target_compile_definitions(binn_unit_tests PRIVATE BINN_DATA_DIR="${BINN_DATA_DIR}"
                           BINN_SCENARIOS="${PROJECT_SOURCE_DIR}/world/scenarios" BINN_DOCS="${PROJECT_SOURCE_DIR}/docs")
binn_set_warnings(binn_unit_tests)
gtest_discover_tests(binn_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The CLI as a user runs it: a real process, exit codes and messages.
add_executable(binn_cli_tests unit/cli_test.cpp)
target_link_libraries(binn_cli_tests PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(binn_cli_tests PRIVATE BINN_EXE="$<TARGET_FILE:binn>" BINN_DATA_DIR="${BINN_DATA_DIR}")
add_dependencies(binn_cli_tests binn)
binn_set_warnings(binn_cli_tests)
gtest_discover_tests(binn_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# Portable by default (issue 16, docs/portability.md): the kernel tests at every lower
# instruction-set level this CPU runs (the default run above uses the highest), no instruction
# above x86-64 outside the dispatched kernels, and the executables on emulated older CPUs.
set(BINN_KERNEL_SUITES "Shunting.*:Models.*:Network.*:FarField.*:Planner.*:CSpace.*:Holonomic.*:Car.*:Coordination.*:Isa.*")
foreach(level x86-64 x86-64-v3)
  add_test(NAME portable.kernels_at_${level}
           COMMAND ${CMAKE_COMMAND} -E env BINN_ISA=${level} $<TARGET_FILE:binn_unit_tests> --gtest_filter=${BINN_KERNEL_SUITES} --gtest_brief=1)
  # "this CPU runs up to x86-64": a CPU without the level; the test is skipped there.
  set_tests_properties(portable.kernels_at_${level} PROPERTIES LABELS "unit;portable"
                       SKIP_REGULAR_EXPRESSION "BINN_ISA=${level}: this CPU")
endforeach()
if(NOT BINN_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME portable.baseline_outside_kernels
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/isa_audit.sh $<TARGET_FILE:binn> $<TARGET_FILE:binn-world> $<TARGET_FILE:binn-robot>)
  add_test(NAME portable.older_cpus_emulated
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/portable_check.sh $<TARGET_FILE:binn> $<TARGET_FILE:binn_unit_tests> ${BINN_DATA_DIR})
  set_tests_properties(portable.baseline_outside_kernels portable.older_cpus_emulated PROPERTIES LABELS "unit;portable")
  set_tests_properties(portable.older_cpus_emulated PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# The docs' command blocks (issue 19): every binn, binn-world and binn-robot invocation in
# README.md, docs/, deploy/README.md and world/README.md uses subcommands and options that exist,
# every repository path they name is there, and the blocks marked `<!-- doc-test: run -->` run.
add_test(NAME docs.commands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs_commands_check.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(docs.commands PROPERTIES LABELS "unit;docs" TIMEOUT 300)

# Installed (issue 16, docs/install.md): a fresh prefix, the trees hidden, swap launched from
# elsewhere (test domain number 2), a downstream find_package(binn) project; the Debian package.
add_test(NAME install.relocated_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} 2)
set_tests_properties(install.relocated_prefix PROPERTIES LABELS "install;dds" SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME install.debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_check.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.debian_package PROPERTIES LABELS install TIMEOUT 300)
add_test(NAME install.engine_only COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/engine_only_check.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(install.engine_only PROPERTIES LABELS install TIMEOUT 600)

# Across hosts (issue 16): three network namespaces joined by veth pairs to a bridge, the world
# on one, the robots on another, binn echo on a third (tests/multihost_check.sh): multicast
# discovery (test domain number 3), a discovery server (4), multicast with netem delay and loss
# where the kernel has netem (5; skipped without), multicast with DDS Security, each host holding
# only its own identities, and a plain participant on the third host getting nothing (10). Root
# only (skipped otherwise).
foreach(mode_number multicast:3 server:4 netem:5 secure:10)
  string(REPLACE ":" ";" mn ${mode_number})
  list(GET mn 0 mode)
  list(GET mn 1 number)
  add_test(NAME multihost.${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_check.sh $<TARGET_FILE_DIR:binn> ${PROJECT_SOURCE_DIR}/world/scenarios/swap.yaml ${mode} ${number})
  set_tests_properties(multihost.${mode} PROPERTIES LABELS "dds;multihost" SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# Reach: every row of every shipped MovingAI scenario file is reached with the defaults.
file(GLOB BINN_SCEN_FILES CONFIGURE_DEPENDS ${BINN_DATA_DIR}/*.scen)
foreach(scen ${BINN_SCEN_FILES})
  get_filename_component(name ${scen} NAME_WE)
  add_test(NAME reach.${name}
           COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DSCEN=${scen}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/reach_check.cmake)
  set_tests_properties(reach.${name} PROPERTIES LABELS "unit;reach" TIMEOUT 1200)
endforeach()

# Reach at any distance (issue 20 item 3): the issue's full-size queries through `binn plan`,
# each with the far field (must reach, on a path within MAX_PERMILLE/1000 of the shortest) and
# without it (must not: the landscape underflows). Minutes each; no DDS.
foreach(spec "2000x2000.double|2000|point|double|1999,1999|0,0|0|1000"
             "2000x2000.float|2000|point|float|1999,1999|0,0|0|1000"
             "200x200x72.float|200|holonomic|float|197,197,36|2,2,0|72|1050")
  string(REPLACE "|" ";" f "${spec}")
  list(GET f 0 name)
  list(GET f 1 size)
  list(GET f 2 robot)
  list(GET f 3 precision)
  list(GET f 4 start)
  list(GET f 5 goal)
  list(GET f 6 headings)
  list(GET f 7 permille)
  add_test(NAME reach.far.${name}
           COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reach-runs/${name}
                   -DSIZE=${size} -DROBOT=${robot} -DPRECISION=${precision} -DSTART=${start} -DGOAL=${goal}
                   -DHEADINGS=${headings} -DMAX_PERMILLE=${permille} -P ${CMAKE_CURRENT_SOURCE_DIR}/far_reach_check.cmake)
  set_tests_properties(reach.far.${name} PROPERTIES LABELS "unit;reach" TIMEOUT 3000)
endforeach()

# The scenario library: every shipped scenario through `binn launch` (separate processes over
# DDS, lockstep), asserting its own success criteria and expectations (the thesis' claim for
# it). Test domain numbers 50 and up, one per file (tests/test_domain.cmake: the run's domain is
# BINN_TEST_DOMAIN_BASE from the environment + the number; the C++ tests have 1..49).
file(GLOB BINN_SCENARIO_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/world/scenarios/*.yaml)
set(binn_scenario_domain 50)
foreach(scenario ${BINN_SCENARIO_FILES})
  get_filename_component(name ${scenario} NAME_WE)
  add_test(NAME scenario.${name}
           COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DSCENARIO=${scenario} -DDOMAIN=${binn_scenario_domain}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scenario-runs/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario_check.cmake)
  # A scenario that states deviations from the thesis (`deviation:`) also gets the label
  # `deviation`: `ctest -L deviation` lists them (docs/reproduction.md).
  file(STRINGS ${scenario} deviation_lines REGEX "^[ -]*deviation:")
  if(deviation_lines)
    set_tests_properties(scenario.${name} PROPERTIES LABELS "dds;scenario;deviation" TIMEOUT 300)
  else()
    set_tests_properties(scenario.${name} PROPERTIES LABELS "dds;scenario" TIMEOUT 300)
  endif()
  math(EXPR binn_scenario_domain "${binn_scenario_domain} + 1")
endforeach()

# A feature removed on purpose: the shuttling-carts aisle with eq. (2.7)'s transient for freed
# cells (model: {freed: recover}) must miss the shipped file's arrival bound (docs/models.md
# "Freed cells"). The copy is made from the shipped file here, so the two cannot drift.
file(READ ${PROJECT_SOURCE_DIR}/world/scenarios/warehouse_aisle_shuttling.yaml binn_shuttling)
string(REPLACE "target: dock, speed: 1.0}" "target: dock, speed: 1.0, model: {freed: recover}}" binn_recover "${binn_shuttling}")
string(REPLACE "name: warehouse_aisle_shuttling" "name: warehouse_aisle_shuttling_recover" binn_recover "${binn_recover}")
if(binn_recover STREQUAL binn_shuttling)
  message(FATAL_ERROR "tests/CMakeLists.txt: warehouse_aisle_shuttling.yaml no longer has the robot line this test edits")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/warehouse_aisle_shuttling_recover.yaml "${binn_recover}")
add_test(NAME scenario.warehouse_aisle_shuttling_recover_misses_its_bound
         COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DSCENARIO=${CMAKE_CURRENT_BINARY_DIR}/warehouse_aisle_shuttling_recover.yaml
                 -DDOMAIN=${binn_scenario_domain} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scenario-runs/warehouse_aisle_shuttling_recover
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/scenario_check.cmake)
set_tests_properties(scenario.warehouse_aisle_shuttling_recover_misses_its_bound PROPERTIES LABELS "dds;scenario" TIMEOUT 300
                     WILL_FAIL TRUE)
math(EXPR binn_scenario_domain "${binn_scenario_domain} + 1")

# Many robots in one map (docs/multi-robot.md): the four MovingAI MAPF maps at k = 16, the
# first 16 rows of each *-random-1.scen, every robot its own binn-robot process, through
# `binn mapf`: every robot on its goal at once, no collision of any kind. Larger k: the bench.
foreach(map random-32-32-10 random-32-32-20 room-32-32-4 maze-32-32-2)
  add_test(NAME mapf.${map}.k16
           COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DMAP=${BINN_DATA_DIR}/${map}.map
                   -DSCEN=${BINN_DATA_DIR}/${map}-random-1.scen -DAGENTS=16 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mapf-runs/${map}
                   -DDOMAIN=${binn_scenario_domain} -P ${CMAKE_CURRENT_SOURCE_DIR}/mapf_check.cmake)
  set_tests_properties(mapf.${map}.k16 PROPERTIES LABELS "dds;mapf" TIMEOUT 900 RUN_SERIAL TRUE)
  math(EXPR binn_scenario_domain "${binn_scenario_domain} + 1")
endforeach()

# Coordinated lockstep runs are reproducible: eight robots in the room map through `binn mapf`,
# twice; every robot runs the rule on the same intents, so the two runs are the same run.
add_test(NAME mapf.room-32-32-4.k8.reproducible
         COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DMAP=${BINN_DATA_DIR}/room-32-32-4.map
                 -DSCEN=${BINN_DATA_DIR}/room-32-32-4-random-1.scen -DDOMAIN=${binn_scenario_domain}
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mapf-runs/reproducible -P ${CMAKE_CURRENT_SOURCE_DIR}/mapf_reproducible.cmake)
set_tests_properties(mapf.room-32-32-4.k8.reproducible PROPERTIES LABELS "dds;mapf" TIMEOUT 600 RUN_SERIAL TRUE)
math(EXPR binn_scenario_domain "${binn_scenario_domain} + 1")
# binn view in Debian's headless Chromium (docs/view.md): against a real-time run, and after a
# lockstep run's end under binn launch --view, and a recorded run replayed.
foreach(mode live launch replay)
  add_test(NAME view.browser.${mode}
           COMMAND ${CMAKE_COMMAND} -DBINN=$<TARGET_FILE:binn> -DROOT=${PROJECT_SOURCE_DIR} -DDOMAIN=${binn_scenario_domain}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/view-runs/${mode} -DMODE=${mode} -P ${CMAKE_CURRENT_SOURCE_DIR}/view_check.cmake)
  set_tests_properties(view.browser.${mode} PROPERTIES LABELS "dds;browser" TIMEOUT 300)
  math(EXPR binn_scenario_domain "${binn_scenario_domain} + 1")
endforeach()
# Every test's number within the 116 that tests/test_domain.cmake and test_domain.hpp allow;
# 114 to 116 are C++ tests' (Robustness.RobotsEndWhenTheirWorldDies' arm,
# Robustness.ACarCommandedOffItsMotionPrimitivesFailsTheRun, Robustness.AWorldThatFallsBehindSlipsItsSchedule).
if(binn_scenario_domain GREATER 114)
  message(FATAL_ERROR "tests/CMakeLists.txt: numbers 50 to ${binn_scenario_domain} needed, 50 to 113 available (tests/test_domain.cmake)")
endif()

# The thesis' claims on the engine alone (tests/claims; also built with -DBINN_SERVICE=OFF).
add_subdirectory(claims)

# binn::dds on this host (real Fast DDS participants; each test on its own domain id).
add_executable(binn_dds_tests dds/dds_test.cpp)
target_link_libraries(binn_dds_tests PRIVATE binn::dds GTest::gtest_main)
target_compile_definitions(binn_dds_tests PRIVATE BINN_DDS_DIR="${PROJECT_SOURCE_DIR}/deploy/dds" BINN_EXE="$<TARGET_FILE:binn>")
add_dependencies(binn_dds_tests binn)
binn_set_warnings(binn_dds_tests)
gtest_discover_tests(binn_dds_tests TEST_FILTER "-DdsChild.*" DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds TIMEOUT 120)

# A test executable that runs the services as separate processes: binn, binn-world and
# binn-robot named to it, and the shipped scenarios; its tests discovered with label dds and
# these extra properties. (DISCOVERY_TIMEOUT goes before PROPERTIES: after it, it would end the
# property list. gtest_discover_tests cannot pass a list, so each has the one label.)
function(binn_process_tests name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE binn::dds binn::world GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE BINN_EXE="$<TARGET_FILE:binn>" BINN_ROBOT_EXE="$<TARGET_FILE:binn-robot>"
                             BINN_WORLD_EXE="$<TARGET_FILE:binn-world>" BINN_SCENARIOS="${PROJECT_SOURCE_DIR}/world/scenarios")
  add_dependencies(${name} binn binn-world binn-robot)
  binn_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds ${ARGN})
endfunction()

# The services as separate processes, started by `binn launch`.
binn_process_tests(binn_launch_tests dds/launch_test.cpp TIMEOUT 180)

# Kill -9 of a robot: the world reports it and it rejoins (test domain 33); the launcher with a
# crashed child (36); 30 % packet loss (31); rogue samples (30); coordination under 20 % loss (40, 41);
# the launcher killed with SIGKILL (42); the world killed (43). Each runs alone
# (RUN_SERIAL): two count zombie shared-memory segments, one times liveliness loss.
binn_process_tests(binn_robustness_tests dds/robustness_test.cpp TIMEOUT 180 RUN_SERIAL TRUE)

# DDS Security (issue 16, item 4; test numbers 8, 9): credentials checked and every bad one named;
# a secure run closed to a plain participant, no robot writing as another, the observer's echo.
binn_process_tests(binn_security_tests dds/security_test.cpp TIMEOUT 240)
