# The CMake package: another project does find_package(VesselDRR) and links VesselDRR::VesselDRRProjectors.
include(CMakePackageConfigHelpers)
set(VesselDRR_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/VesselDRR)
install(EXPORT VesselDRRTargets NAMESPACE VesselDRR:: DESTINATION ${VesselDRR_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/VesselDRRConfig.cmake.in
  ${PROJECT_BINARY_DIR}/VesselDRRConfig.cmake
  INSTALL_DESTINATION ${VesselDRR_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/VesselDRRConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/VesselDRRConfig.cmake ${PROJECT_BINARY_DIR}/VesselDRRConfigVersion.cmake
  DESTINATION ${VesselDRR_INSTALL_CMAKEDIR})
# Use from a build tree as well: -DVesselDRR_DIR=<build>.
export(EXPORT VesselDRRTargets NAMESPACE VesselDRR:: FILE ${PROJECT_BINARY_DIR}/VesselDRRTargets.cmake)
