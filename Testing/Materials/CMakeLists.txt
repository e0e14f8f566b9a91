# The material seam, end to end: a material made up in the test (one MaterialLibrary::Register
# call), a scene object naming it, its stack from the exact projector through
# VesselProjectionImageFilter, and the transmission PolychromaticTransmissionImageFilter makes of it.
vdrr_add_gtest(NAME VesselDRRMaterialSeamTests
  SOURCES vdrrMaterialSeamTest.cxx
  LIBS VesselDRRProjectors VesselDRRXRay)
