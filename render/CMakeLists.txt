# Off-screen rendering with OSMesa to PNG: success-region maps, trace plots, 3D snapshots.
graspctl_library(render
  DEPENDS graspctl::controller)
