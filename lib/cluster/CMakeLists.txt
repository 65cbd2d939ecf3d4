# otl::cluster: preprocessing, Euclidean clustering (grid; KD-tree on hosts), volumetric
# filter, cluster geometry.  Links only otl::core; nanoflann is a private, header-only
# dependency of one translation unit (kdtree_index.cpp), built with exceptions.
set(_otl_kdtree_default ON)
if(OTL_BAREMETAL)
  set(_otl_kdtree_default OFF)
endif()
option(OTL_ENABLE_KDTREE "Build the nanoflann KD-tree clusterer (host only: uses exceptions and the heap)"
       ${_otl_kdtree_default})

otl_add_module(cluster
  SOURCES
    src/config.cpp
    src/cell_hash.cpp
    src/cluster_set.cpp
    src/cluster_geometry.cpp
    src/assembler.cpp
    src/grid_clusterer.cpp
    src/kdtree_clusterer.cpp
    src/clusterer.cpp
    src/preprocess.cpp
    src/voxel_grid.cpp
    src/inlier_counter.cpp
    src/volumetric.cpp
    src/self_test.cpp
  DEPENDS otl::core)

if(OTL_ENABLE_KDTREE)
  find_package(nanoflann 1.4 REQUIRED)
  target_sources(otl_cluster PRIVATE src/kdtree_index.cpp)
  # Include path only (no link dependency to export): nanoflann is header-only.
  target_include_directories(otl_cluster SYSTEM PRIVATE
    $<BUILD_INTERFACE:$<TARGET_PROPERTY:nanoflann::nanoflann,INTERFACE_INCLUDE_DIRECTORIES>>)
  # Source options come after the target's -fno-exceptions -fno-rtti and win.
  set_source_files_properties(src/kdtree_index.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
else()
  target_sources(otl_cluster PRIVATE src/kdtree_unavailable.cpp)
endif()
