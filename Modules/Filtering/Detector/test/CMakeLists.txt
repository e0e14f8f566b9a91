vdrr_add_gtest(NAME VesselDRRDetectorTests
  SOURCES vdrrDetectorImageFilterTest.cxx vdrrXADisplayImageFilterTest.cxx
  LIBS VesselDRRDetector)
