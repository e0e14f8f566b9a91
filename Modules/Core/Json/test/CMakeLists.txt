vdrr_add_gtest(NAME vdrrJsonTest
  SOURCES vdrrJsonTest.cxx
  LIBS VesselDRRJson)
