# IO/Scene: reading and writing `*.scene.json` (Documentation/Formats.md): objects, cylinders, μ, CSG
# expressions and optional views, with errors that name the file, the JSON path and the value.
vdrr_add_module(NAME VesselDRRSceneIO
  SOURCES src/vdrrSceneJson.cxx
  PUBLIC_DEPENDS VesselDRRGeometry VesselDRRProjectionIO VesselDRRJson)
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
