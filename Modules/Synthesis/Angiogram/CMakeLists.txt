# Synthesis/Angiogram: the imaging chain from a vessel tree to displayed, labelled X-ray frames:
# contrast (a bolus along the tree), cardiac motion, anatomy, polychromatic physics, detector,
# display, and the label outputs (mask, label map, depth, projected centrelines). The chain runs in
# memory (AngiogramSequenceRenderer: a still frame or a run); the writers (AngiogramOutputs) only write.
vdrr_add_module(NAME VesselDRRAngiogram
  SOURCES
    src/vdrrVesselTree.cxx
    src/vdrrContrastBolus.cxx
    src/vdrrContrastMixing.cxx
    src/vdrrAorticReflux.cxx
    src/vdrrGuidingCatheter.cxx
    src/vdrrGuidewire.cxx
    src/vdrrCardiacMotion.cxx
    src/vdrrCentrelineProjection.cxx
    src/vdrrDatasetTree.cxx
    src/vdrrAngiogramRenderer.cxx
    src/vdrrAngiogramSequenceRenderer.cxx
    src/vdrrAngiogramOutputs.cxx
    src/vdrrAngiogramOptions.cxx
    src/vdrrAngiogramSettingsKeys.cxx
    src/vdrrAngiogramRun.cxx
    src/vdrrDatasetWork.cxx
    src/vdrrDataset.cxx
    src/vdrrDatasetEstimate.cxx
  PUBLIC_DEPENDS VesselDRRProjectors VesselDRRProjectionIO VesselDRRSceneIO VesselDRRVesselIO VesselDRRTreeGenerator VesselDRRHeart VesselDRRAnatomy VesselDRRXRay VesselDRRDetector VesselDRRJson
    ${ITK_LIBRARIES})
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
