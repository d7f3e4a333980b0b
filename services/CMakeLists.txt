add_subdirectory(lattice)
add_subdirectory(common)
add_subdirectory(tools)
