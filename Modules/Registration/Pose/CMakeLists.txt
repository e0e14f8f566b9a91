# Registration/Pose: 2-D/3-D registration of a vessel tree to angiogram frames (vdrr-register): the
# frames' vessel distance maps, the centreline-to-distance metric, the ITK v4 optimisation coarse to
# fine, overlays, and the known-answer cases the benchmark and the tests register.
vdrr_add_module(NAME VesselDRRRegistration
  SOURCES
    src/vdrrVesselDistanceMap.cxx
    src/vdrrPoseMetricBase.cxx
    src/vdrrCentrelineDistanceMetric.cxx
    src/vdrrVesselImageMetric.cxx
    src/vdrrPoseRegistration.cxx
    src/vdrrPoseOverlay.cxx
    src/vdrrRegistrationCase.cxx
  PUBLIC_DEPENDS VesselDRRAngiogram VesselDRRComparison VesselDRRJson ${ITK_LIBRARIES})
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
