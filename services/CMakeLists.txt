add_subdirectory(lattice)
add_subdirectory(tools)
