# Core/Common: the small pieces every module shares: the one-line input error, the one range check
# of parameters and atomic file writes. (JSON lives in Core/Json.)
add_library(VesselDRRCommon INTERFACE)
add_library(VesselDRR::VesselDRRCommon ALIAS VesselDRRCommon)
target_include_directories(VesselDRRCommon INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR>)
install(TARGETS VesselDRRCommon EXPORT VesselDRRTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR)
