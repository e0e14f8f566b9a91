# Accuracy of the projectors on the bundled coronary tree, against the exact projector.
vdrr_add_gtest(NAME VesselDRRAccuracyTests
  SOURCES vdrrCoronaryAccuracyTest.cxx
  LIBS VesselDRRProjectors VesselDRRSceneIO VesselDRRProjectionIO)
