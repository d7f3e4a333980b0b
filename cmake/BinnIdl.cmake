# binn_add_idl(TARGET IDL): generate C++ type support for IDL with fastddsgen at build time
# (with -typeobject, so the types are visible to introspection tools and content filters)
# into the build tree, and build it as a static library. Generated code is never committed.
# The generated constructors' TypeObject registration is made once-only (once_register.cmake).
find_program(FASTDDSGEN fastddsgen REQUIRED)

function(binn_add_idl target idl)
  get_filename_component(name ${idl} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/gen)
  set(srcs ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx ${out}/${name}TypeObject.cxx)
  set(hdrs ${out}/${name}.h ${out}/${name}PubSubTypes.h ${out}/${name}TypeObject.h)
  add_custom_command(
    OUTPUT ${srcs} ${hdrs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${FASTDDSGEN} -typeobject -replace -d ${out} ${idl}
    COMMAND ${CMAKE_COMMAND} -DFILE=${out}/${name}.cxx -DNAME=${name} -P ${PROJECT_SOURCE_DIR}/cmake/once_register.cmake
    DEPENDS ${idl} ${PROJECT_SOURCE_DIR}/cmake/once_register.cmake
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  add_library(${target} STATIC ${srcs} ${hdrs})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  # Generated code: include as <binn.h>, <binnPubSubTypes.h>; no project warnings on it.
  target_include_directories(${target} SYSTEM PUBLIC ${out})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
endfunction()
