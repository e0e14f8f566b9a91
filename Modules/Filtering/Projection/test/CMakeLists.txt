vdrr_add_gtest(NAME VesselDRRProjectorsTests
  SOURCES vdrrPointSamplingProjectorTest.cxx vdrrVesselProjectionImageFilterTest.cxx
    vdrrVoxelProjectorTest.cxx
    vdrrExactProjectorTest.cxx
    vdrrBolusAndLabelsTest.cxx
    vdrrProjectorFactoryTest.cxx
    vdrrMaterialStacksTest.cxx
  LIBS VesselDRRProjectors)
