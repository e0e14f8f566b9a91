# Synthesis/Heart: the one heart of the synthetic anatomy. The tree generator grows coronaries on its
# surface, the thorax phantom draws its shadow and cardiac motion contracts about its long axis, so
# all three read this one model.
vdrr_add_module(NAME VesselDRRHeart
  SOURCES src/vdrrHeartModel.cxx
  PUBLIC_DEPENDS VesselDRRCommon Eigen3::Eigen)
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
