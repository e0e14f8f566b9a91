vdrr_add_gtest(NAME VesselDRRProjectorsTests
  SOURCES vdrrPointSamplingProjectorTest.cxx vdrrSplatterTest.cxx vdrrVesselProjectionImageFilterTest.cxx
    vdrrVoxelProjectorTest.cxx
    vdrrExactProjectorTest.cxx
    vdrrBolusAndLabelsTest.cxx
    vdrrProjectorFactoryTest.cxx
    vdrrMaterialStacksTest.cxx
    vdrrParallelBeamTest.cxx
  LIBS VesselDRRProjectors)
# The exact projector's section tests build their sections with the geometry tests' MakeSection.
target_include_directories(VesselDRRProjectorsTests PRIVATE ${PROJECT_SOURCE_DIR}/Modules/Core/Geometry/test)
