# The LCA fixture's provenance (Data/Scenes/make_lca_scene.py, frozen beside the data it made): it
# still writes the committed files, and its own Python copy of the C-arm convention agrees with the
# library's: the lca-small views written as explicit vectors by the script render, with the exact
# projector, the image of the C-arm views (the Regression.lca-small-exact baseline, same tolerance).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(script ${PROJECT_SOURCE_DIR}/Data/Scenes/make_lca_scene.py)
set(out ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME Provenance.LcaScriptWritesTheFixture
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${script} -DDATA=${PROJECT_SOURCE_DIR}/Data
    -DOUT=${out}/script -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckLcaScript.cmake)

add_test(NAME Provenance.LcaScriptExplicitViews
  COMMAND ${Python3_EXECUTABLE} ${script} -o ${out}/explicit.scene.json
    --explicit-views ${out}/lca-small-explicit.views.json)
set_tests_properties(Provenance.LcaScriptExplicitViews PROPERTIES FIXTURES_SETUP lca-explicit-views)

add_test(NAME Provenance.LcaScriptCArmCopyMatchesTheLibrary
  COMMAND ${VDRR_ITK_TEST_DRIVER}
    --compare ${out}/render-explicit/line-integrals.mha ${VDRR_BASELINE_DIR}/lca-small-exact.mha
    --compareIntensityTolerance ${VDRR_REGRESSION_INTENSITY_TOLERANCE}
    --compareNumberOfPixelsTolerance ${VDRR_REGRESSION_PIXEL_TOLERANCE}
    --compareRadiusTolerance 0
    $<TARGET_FILE:vdrr-render> ${PROJECT_SOURCE_DIR}/Data/Scenes/lca.scene.json
      --views ${out}/lca-small-explicit.views.json -o ${out}/render-explicit --section-length 0.5 --method exact)
set_tests_properties(Provenance.LcaScriptCArmCopyMatchesTheLibrary PROPERTIES FIXTURES_REQUIRED lca-explicit-views)
set_tests_properties(Provenance.LcaScriptWritesTheFixture Provenance.LcaScriptExplicitViews
  Provenance.LcaScriptCArmCopyMatchesTheLibrary PROPERTIES LABELS provenance)
