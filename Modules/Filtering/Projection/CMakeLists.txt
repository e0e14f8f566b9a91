# Filtering/Projection: the projectors (integrators) and the ITK filter that drives them:
# VesselProjectionImageFilter produces the projection stack of line integrals for every view of a
# ProjectionGeometry; PointSamplingProjector is the seed method (METHOD.md §5–7).
vdrr_add_module(NAME VesselDRRProjectors
  SOURCES
    src/vdrrPointSamplingProjector.cxx
    src/vdrrSplatter.cxx
    src/vdrrVesselProjectionImageFilter.cxx
    src/vdrrIntensity.cxx
  PUBLIC_DEPENDS VesselDRRGeometry VesselDRRProjection ${ITK_LIBRARIES})
target_include_directories(VesselDRRProjectors PUBLIC $<BUILD_INTERFACE:${ITK_INCLUDE_DIRS}>)
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
