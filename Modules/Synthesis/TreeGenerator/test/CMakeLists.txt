vdrr_add_gtest(NAME VesselDRRTreeGeneratorTests
  SOURCES vdrrTreeGeneratorTest.cxx
  LIBS VesselDRRTreeGenerator VesselDRRSceneIO)
