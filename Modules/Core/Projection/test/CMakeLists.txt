vdrr_add_gtest(NAME vdrrProjectionGeometryTest
  SOURCES vdrrProjectionGeometryTest.cxx
  LIBS VesselDRRProjection)
