set(VDOCK_MARKER_ESTIMATE_SOURCES
  rmga/marker_fitness.cc rmga/genetic_search.cc rmga/pose_refiner.cc rmga/centroid_refiner.cc rmga/rmga_estimator.cc
  blob_triangulation.cc blob_estimator.cc)
vdock_add_library(vdock_estimate SOURCES ${VDOCK_MARKER_ESTIMATE_SOURCES}
  DEPS vdock_vision vdock_camera vdock_target vdock_geometry)
