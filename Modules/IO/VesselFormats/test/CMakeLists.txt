vdrr_add_gtest(NAME VesselDRRVesselIOTests
  SOURCES vdrrVesselFormatsTest.cxx vdrrVtkFormatTest.cxx
  LIBS VesselDRRVesselIO ${ITK_LIBRARIES})
