# Post-processes fastddsgen 2.3's ${NAME}.cxx (cmake -DFILE=... -DNAME=... -P once_register.cmake).
# With -typeobject, fastddsgen makes every generated struct's constructor call
# register${NAME}Types(), which re-adds every TypeObject to Fast DDS's factory (map lookups
# and compares for all types) each time any sample, or any Vec2 inside one, is constructed:
# measured ~0.4 ms of a robot's 0.66 ms per tick. The types are registered once instead (on
# the first construction, thread-safe), which is all the registration needs.
file(READ "${FILE}" text)
string(REPLACE "    register${NAME}Types();"
               "    static const bool binn_types_registered = (register${NAME}Types(), true);\n    (void)binn_types_registered;"
               patched "${text}")
if(patched STREQUAL text)
  message(FATAL_ERROR "once_register: no 'register${NAME}Types();' in ${FILE} (fastddsgen output changed?)")
endif()
file(WRITE "${FILE}" "${patched}")
