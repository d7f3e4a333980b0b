# Install rules, the CMake package config and the Debian package (docs/install.md).
#
# `cmake --install build --prefix P` gives
#   P/bin/{binn,binn-world,binn-robot}      (with -DBINN_SERVICE=ON, the default)
#   P/share/binn/dds/*.xml                  DDS profiles: the executables find them at ../share/binn/dds
#   P/share/binn/scenarios/*.yaml           the shipped scenarios
#   P/share/binn/movingai/                  the MovingAI maps binn mapf and the docs use
#   P/share/binn/binn.env.example           the systemd units' environment file
#   P/lib/systemd/system/*.service          systemd units, their ExecStart in P/bin
#   P/share/doc/binn/                       README, docs/, deploy/README as deploy.md
#   P/include/binn/{lattice,control}/, P/lib/libbinn_{lattice,control}.a,
#   P/lib/cmake/binn/                       find_package(binn): binn::lattice, binn::control
# The build tree has the same layout for what the executables look up (build/bin,
# build/share/binn/dds), so nothing finds its files through a compiled-in path.
include(CMakePackageConfigHelpers)

set_target_properties(binn_lattice PROPERTIES EXPORT_NAME lattice)
set_target_properties(binn_control PROPERTIES EXPORT_NAME control)
target_include_directories(binn_lattice PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(binn_control PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
install(TARGETS binn_lattice binn_control EXPORT binnTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/services/lattice/include/ ${PROJECT_SOURCE_DIR}/services/control/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
set(BINN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/binn)
install(EXPORT binnTargets NAMESPACE binn:: DESTINATION ${BINN_CMAKE_DIR} COMPONENT dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/binnConfig.cmake.in ${PROJECT_BINARY_DIR}/binnConfig.cmake
                              INSTALL_DESTINATION ${BINN_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/binnConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/binnConfig.cmake ${PROJECT_BINARY_DIR}/binnConfigVersion.cmake
        DESTINATION ${BINN_CMAKE_DIR} COMPONENT dev)

# The service: executables, profiles, scenarios, units, docs. Called once the targets exist.
function(binn_install_service)
  set(bin ${PROJECT_BINARY_DIR}/bin)
  set_target_properties(binn binn-world binn-robot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${bin})
  file(GLOB profiles CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/deploy/dds/*.xml)
  foreach(f ${profiles})  # the build tree's share/binn/dds, beside build/bin
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${PROJECT_BINARY_DIR}/share/binn/dds/${name} COPYONLY)
  endforeach()
  install(TARGETS binn binn-world binn-robot RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT service)
  install(FILES ${profiles} DESTINATION ${CMAKE_INSTALL_DATADIR}/binn/dds COMPONENT service)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/world/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/binn/scenarios
          COMPONENT service FILES_MATCHING PATTERN "*.yaml")
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/data/movingai/ DESTINATION ${CMAKE_INSTALL_DATADIR}/binn/movingai
          COMPONENT service)
  install(FILES ${PROJECT_SOURCE_DIR}/deploy/systemd/binn.env.example DESTINATION ${CMAKE_INSTALL_DATADIR}/binn COMPONENT service)
  # The units start the installed executables: their ExecStart is filled in at install time
  # (a DESTDIR or CPack staging folder is not part of the path).
  foreach(unit binn-world@.service binn-robot@.service)
    install(CODE "
      file(READ \"${PROJECT_SOURCE_DIR}/deploy/systemd/${unit}\" text)
      string(REPLACE \"/usr/local/bin/\" \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}/\" text \"\${text}\")
      file(WRITE \"${PROJECT_BINARY_DIR}/systemd/${unit}\" \"\${text}\")" COMPONENT service)
    install(FILES ${PROJECT_BINARY_DIR}/systemd/${unit} DESTINATION lib/systemd/system COMPONENT service)
  endforeach()
  file(GLOB docs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
  install(FILES ${PROJECT_SOURCE_DIR}/README.md ${docs} DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT service)
  install(FILES ${PROJECT_SOURCE_DIR}/deploy/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME deploy.md COMPONENT service)
endfunction()

# `cpack -G DEB` in the build folder: binn_VERSION_amd64.deb, installing into /usr.
set(CPACK_PACKAGE_NAME binn)
set(CPACK_PACKAGE_VENDOR "binn")
set(CPACK_PACKAGE_CONTACT "binn maintainers <binn@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)           # Depends from the executables' libraries (dpkg-shlibdeps)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS fastdds-tools)  # the units' `fastdds shm clean`
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
include(CPack)
