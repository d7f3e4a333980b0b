# A downstream project of the installed binn package (tests/install_check.sh builds it against
# a fresh `cmake --install` prefix): find_package(binn) must give binn::lattice and binn::control.
cmake_minimum_required(VERSION 3.25)
project(binn_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(binn 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE binn::lattice binn::control)
