# Property-based tests: random but valid scenes and views through every projector (issue 5).
vdrr_add_gtest(NAME VesselDRRPropertyTests
  SOURCES vdrrRandomSceneRenderTest.cxx
  LIBS VesselDRRProjectors VesselDRRSceneIO)
