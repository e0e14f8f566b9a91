vdrr_add_gtest(NAME VesselDRRAngiogramTests
  SOURCES vdrrVesselTreeTest.cxx vdrrContrastBolusTest.cxx vdrrCardiacMotionTest.cxx vdrrAngiogramLabelsTest.cxx
    vdrrAngiogramRendererTest.cxx vdrrAngiogramSequenceRendererTest.cxx
  LIBS VesselDRRAngiogram VesselDRRSceneIO)
