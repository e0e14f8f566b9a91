vdrr_add_gtest(NAME VesselDRRGeometryTests
  SOURCES
    vdrrTrajectoryTest.cxx
    vdrrArcLengthTableTest.cxx
    vdrrGeneralizedCylinderTest.cxx
    vdrrSectionTest.cxx
    vdrrSectionIndexTest.cxx
    vdrrCompiledSceneTest.cxx
    vdrrExactlyOnceTest.cxx
    vdrrQuadricSolidsTest.cxx
  LIBS VesselDRRGeometry)
