vdrr_add_gtest(NAME VesselDRRXRayTests
  SOURCES vdrrMaterialsTest.cxx vdrrSpectrumTest.cxx vdrrPolychromaticTest.cxx
  LIBS VesselDRRXRay)
