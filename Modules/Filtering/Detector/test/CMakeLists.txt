vdrr_add_gtest(NAME VesselDRRDetectorTests
  SOURCES vdrrDetectorModelTest.cxx vdrrXADisplayTest.cxx
  LIBS VesselDRRDetector)
