# edgetrack::perception — ground removal, clustering, structure models, side
# selection, edge fitting (CGAL + smoothing spline) and the Frenet state.
# PCL and CGAL stay in the .cpp files (compile time).
set(EDGETRACK_PERCEPTION_SOURCES
  # segmentation (segmentation.hpp)
  src/segmentation/ground.cpp
  src/segmentation/clusters.cpp
  src/segmentation/models.cpp
  # the facade (edge_tracker.hpp)
  src/tracker/edge_tracker.cpp
  # edge fitting (edge_fit.hpp)
  src/edge_fit/smoothing_spline.cpp
  src/edge_fit/reference_arc.cpp
  src/edge_fit/ordering.cpp
  src/edge_fit/sampling.cpp
  src/edge_fit/edge_curve.cpp
  src/edge_fit/baselines.cpp
  )
if(EDGETRACK_PERCEPTION_SOURCES)
  edgetrack_add_library(perception ${EDGETRACK_PERCEPTION_SOURCES})
  target_include_directories(edgetrack_perception PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(edgetrack_perception PUBLIC edgetrack::fusion
    PRIVATE CGAL::CGAL pcl_common pcl_search pcl_kdtree pcl_sample_consensus pcl_segmentation)
  target_include_directories(edgetrack_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
else()
  # placeholder until the sources land
  edgetrack_add_library(perception INTERFACE)
  target_link_libraries(edgetrack_perception INTERFACE edgetrack::data)
endif()
