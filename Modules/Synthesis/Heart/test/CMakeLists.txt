vdrr_add_gtest(NAME VesselDRRHeartTests
  SOURCES vdrrHeartModelTest.cxx
  LIBS VesselDRRHeart)
