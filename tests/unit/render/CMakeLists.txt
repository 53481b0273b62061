# Tests of parapath_render (client/render/svg_render.h): the SVG is parsed as
# XML (libexpat) and its structure and coordinates checked.
find_package(EXPAT REQUIRED)

# The test DOM, also used by tests/integration/cli_test.cc.
add_library(parapath_test_svg_dom STATIC svg_dom.cc)
target_include_directories(parapath_test_svg_dom PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(parapath_test_svg_dom PUBLIC EXPAT::EXPAT PRIVATE parapath_warnings)

parapath_test(svg_render_test.cc LIBS parapath_render parapath_test_svg_dom)

# The map drawing (client/render/map_render.h); its embedded PNG is decoded
# with GraphicsMagick to check the cells' shades.
parapath_test(map_render_test.cc
  LIBS parapath_render parapath_test_svg_dom PkgConfig::GraphicsMagickPP)
