vdrr_add_gtest(NAME VesselDRRAnatomyTests
  SOURCES vdrrThoraxPhantomTest.cxx
  LIBS VesselDRRAnatomy)
# For looking at the phantom (writes PNGs; not run by ctest).
add_executable(vdrrThoraxPhantomLook vdrrThoraxPhantomLook.cxx)
target_link_libraries(vdrrThoraxPhantomLook PRIVATE VesselDRRAnatomy)
