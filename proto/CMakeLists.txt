# The daemon <-> pad messages: proto/armap.idl through Cyclone's idlc (C types + topic
# descriptors). idlc_generate makes an INTERFACE target whose generated .c would be compiled into
# every consumer; armap_proto compiles it once and is what everyone links (architecture.md §3).
# find_package(CycloneDDS) is at the top level with the other packages, so CycloneDDS::ddsc is
# visible to every directory that links armap_proto.
idlc_generate(TARGET armap_idl FILES armap.idl WARNINGS no-implicit-extensibility)

add_library(armap_proto STATIC)
target_link_libraries(armap_proto PRIVATE armap_idl PUBLIC CycloneDDS::ddsc)
# armap.h, as #include "armap.h"
target_include_directories(armap_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
