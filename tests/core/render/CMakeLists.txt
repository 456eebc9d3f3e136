# Tests for core/render: pixels where the geometry says they must be.
armap_test(test_render_image SOURCES image_test.cpp DEPS armap_render)
armap_test(test_render_top_view SOURCES top_view_test.cpp DEPS armap_render)
armap_test(test_render_histogram SOURCES histogram_chart_test.cpp DEPS armap_render)
