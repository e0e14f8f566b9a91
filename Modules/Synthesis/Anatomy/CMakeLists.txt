# Synthesis/Anatomy: background anatomy for synthetic angiograms (issue 4): a thorax phantom of
# analytic quadrics (body, lungs, heart, diaphragm) and generalised-cylinder bones (spine, ribs)
# rendered as one mass-thickness image per material for the polychromatic physics.
vdrr_add_module(NAME VesselDRRAnatomy
  SOURCES src/vdrrThoraxPhantom.cxx
  PUBLIC_DEPENDS VesselDRRProjectors VesselDRRGeometry VesselDRRProjection VesselDRRHeart ${ITK_LIBRARIES})
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
