vdrr_add_gtest(NAME VesselDRRProgressTests
  SOURCES vdrrProgressBarTest.cxx
  LIBS VesselDRRProgress)
