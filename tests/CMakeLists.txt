# tests/ mirrors the source tree.
add_subdirectory(core)
