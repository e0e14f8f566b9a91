vdrr_add_gtest(NAME VesselDRRVesselIOTests
  SOURCES vdrrVesselFormatsTest.cxx
  LIBS VesselDRRVesselIO ${ITK_LIBRARIES})
