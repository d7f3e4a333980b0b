# binn::world — scenario files and the Box2D simulation; binn-world — the world service.
add_library(binn_world src/scenario.cpp src/simulation.cpp src/landscape.cpp src/files.cpp src/movingai.cpp src/occupancy_map.cpp)
add_library(binn::world ALIAS binn_world)
target_include_directories(binn_world PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(binn_world PUBLIC binn::lattice box2d::box2d PRIVATE yaml-cpp)
binn_set_warnings(binn_world)

add_executable(binn-world src/binn_world_main.cpp src/world_run.cpp)
target_link_libraries(binn-world PRIVATE binn::world binn::dds CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
binn_set_warnings(binn-world)
