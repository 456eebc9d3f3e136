# armapd and its parts (docs/ARCHITECTURE.md, "Who owns what"): one folder per library.
add_subdirectory(dds)
