# armap_render: pure rasterisers for the pictures of a run (topview.png, the evaluator's error map
# and histogram): an RGB image, colour maps, lines, a tiny built-in font, the top view and a
# histogram chart. No I/O: io::write_png writes the image.
armap_library(armap_render
  SOURCES
    src/image.cpp
    src/colour_map.cpp
    src/raster.cpp
    src/font.cpp
    src/top_view.cpp
    src/histogram_chart.cpp
  DEPS Eigen3::Eigen)
