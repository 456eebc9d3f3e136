# tests/ mirrors the source tree: tests/core/<lib>, tests/sim/<lib>, tests/tools, tests/hil.
add_subdirectory(core)
add_subdirectory(core/io)
add_subdirectory(core/config)
add_subdirectory(core/bundle)
add_subdirectory(sim/world)
add_subdirectory(sim/sensors)
add_subdirectory(tools)
