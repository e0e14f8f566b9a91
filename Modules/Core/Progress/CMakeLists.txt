# Core/Progress: the one text progress bar every application draws (and a scripting binding can
# reuse): fed fractions by a caller, or following an ITK process object's ProgressEvent.
vdrr_add_module(NAME VesselDRRProgress
  SOURCES
    src/vdrrProgressBar.cxx
  PUBLIC_DEPENDS ${ITK_LIBRARIES})
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
