# binn::idl — the DDS types of binn.idl, generated at build time.
binn_add_idl(binn_idl ${CMAKE_CURRENT_SOURCE_DIR}/binn.idl)
add_library(binn::idl ALIAS binn_idl)
