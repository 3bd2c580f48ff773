# Off-screen rendering with OSMesa to PNG: success-region maps, trace plots, 3D snapshots.
graspctl_library(render
  SOURCES image.cpp osmesa_target.cpp font.cpp canvas.cpp plot.cpp success_map.cpp trace_plot.cpp snapshot.cpp
    quality_plot.cpp
  DEPENDS graspctl::controller
  PRIVATE_DEPENDS PkgConfig::OSMESA PNG::PNG Freetype::Freetype fmt::fmt)
