# The mapper's topview.png on a real map: cost of each step and the picture (core/render/README.md).
add_executable(topview_bench topview_bench.cpp)
target_link_libraries(topview_bench PRIVATE armap_warnings armap_render armap_io armap_eval)
