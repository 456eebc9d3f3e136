# Test support shared by the test binaries (and the benchmarks that count allocations).
# armap_test_support: header-only helpers (a scratch directory, whole-file byte I/O).
add_library(armap_test_support INTERFACE)
target_include_directories(armap_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# armap_test_counting_allocator: replaces the global operator new/delete with counting ones. Link it
# ONLY into binaries that count allocations: it changes the allocator of the whole program. An
# OBJECT library so the replacement is always linked in (a static archive member would be pulled
# in only through allocation_count()).
add_library(armap_test_counting_allocator OBJECT src/counting_allocator.cpp)
target_include_directories(armap_test_counting_allocator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(armap_test_counting_allocator PRIVATE armap_warnings)
