# Issue 5, must-be-true (1): a .tre, an SWC and a CSV tree written by the project from one scene
# render to the same image as the scene itself (exact projector), and the sample files in
# Data/Formats are what vdrr-convert writes today.
vdrr_add_gtest(NAME VesselDRRFormatsTests
  SOURCES vdrrFormatsRenderTest.cxx
  LIBS VesselDRRVesselIO VesselDRRProjectors VesselDRRProjectionIO ${ITK_LIBRARIES})

set(F ${PROJECT_SOURCE_DIR}/Data/Formats)
foreach(ext tre swc csv)
  add_test(NAME Formats.convert.${ext}
    COMMAND ${CMAKE_COMMAND}
      -DCONVERT=$<TARGET_FILE:vdrr-convert>
      -DINPUT=${F}/branching-tree.scene.json
      -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/branching-tree.${ext}
      -DEXPECTED=${F}/branching-tree.${ext}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckConvert.cmake)
  set_tests_properties(Formats.convert.${ext} PROPERTIES LABELS formats)
endforeach()

# vdrr-render and vdrr-inspect take every format (through vdrr::LoadScene).
foreach(ext tre swc csv)
  add_test(NAME Formats.render.${ext}
    COMMAND vdrr-render ${F}/branching-tree.${ext} --views ${F}/branching-tree.views.json --method exact
      -o ${CMAKE_CURRENT_BINARY_DIR}/render-${ext})
  add_test(NAME Formats.inspect.${ext} COMMAND vdrr-inspect ${F}/branching-tree.${ext})
  set_tests_properties(Formats.render.${ext} Formats.inspect.${ext} PROPERTIES LABELS formats)
endforeach()
