vdrr_add_gtest(NAME VesselDRRRegistrationTests
  SOURCES vdrrVesselDistanceMapTest.cxx vdrrCentrelineDistanceMetricTest.cxx vdrrPoseRegistrationTest.cxx
    vdrrVesselImageMetricTest.cxx
  LIBS VesselDRRRegistration)
