# Core/Common: the small pieces every module shares: the one-line input error, atomic file writes
# and the JSON readers' error-message helpers (hence nlohmann_json).
add_library(VesselDRRCommon INTERFACE)
add_library(VesselDRR::VesselDRRCommon ALIAS VesselDRRCommon)
target_include_directories(VesselDRRCommon INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR>)
target_link_libraries(VesselDRRCommon INTERFACE nlohmann_json::nlohmann_json)
install(TARGETS VesselDRRCommon EXPORT VesselDRRTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/VesselDRR)
