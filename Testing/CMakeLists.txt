# Testing: ITK-style regression tests (run an application, compare its image with a baseline in
# Data/Baseline with itkTestDriver --compare and explicit tolerances), application-level checks,
# and the benchmarks. Unit tests live with their modules (Modules/*/*/test).

find_program(VDRR_ITK_TEST_DRIVER NAMES itkTestDriver itkTestDriver-${ITK_VERSION_MAJOR}.${ITK_VERSION_MINOR}
  HINTS ${ITK_DIR}/../../../bin /usr/bin REQUIRED)
set(VDRR_BASELINE_DIR ${PROJECT_SOURCE_DIR}/Data/Baseline)
set(VDRR_REGRESSION_DIR ${CMAKE_CURRENT_BINARY_DIR}/Regression)

# Tolerances. Renders are bit-identical on one build whatever the thread count (tested below with
# tolerance 0); against a stored baseline we allow 1e-5 per pixel (line integrals are O(0.01–1)),
# enough for float rounding that differs between compilers (FMA contraction) and nothing more.
set(VDRR_REGRESSION_INTENSITY_TOLERANCE 1e-5)
set(VDRR_REGRESSION_PIXEL_TOLERANCE 0)

add_custom_target(vdrr-update-baselines
  COMMENT "Regenerating Data/Baseline: do this only on purpose, and say why in the commit message")

# vdrr_add_render_regression(NAME scene views [render options...])
function(vdrr_add_render_regression name scene views)
  set(out ${VDRR_REGRESSION_DIR}/${name})
  set(baseline ${VDRR_BASELINE_DIR}/${name}.mha)
  add_test(NAME Regression.${name}
    COMMAND ${VDRR_ITK_TEST_DRIVER}
      --compare ${out}/line-integrals.mha ${baseline}
      --compareIntensityTolerance ${VDRR_REGRESSION_INTENSITY_TOLERANCE}
      --compareNumberOfPixelsTolerance ${VDRR_REGRESSION_PIXEL_TOLERANCE}
      --compareRadiusTolerance 0
      $<TARGET_FILE:vdrr-render> ${scene} --views ${views} -o ${out} --section-length 0.5 ${ARGN})
  set_tests_properties(Regression.${name} PROPERTIES LABELS regression FIXTURES_SETUP ${name})
  add_custom_command(TARGET vdrr-update-baselines POST_BUILD
    COMMAND $<TARGET_FILE:vdrr-render> ${scene} --views ${views} -o ${out} --section-length 0.5 ${ARGN}
    COMMAND ${CMAKE_COMMAND} -E copy ${out}/line-integrals.mha ${baseline}
    VERBATIM)
endfunction()

set(S ${PROJECT_SOURCE_DIR}/Data/Scenes)
set(V ${PROJECT_SOURCE_DIR}/Data/Views)
vdrr_add_render_regression(lca-small ${S}/lca.scene.json ${V}/lca-small.views.json --delta 0.2 --threads 2)
vdrr_add_render_regression(branching-union ${S}/branching-union.scene.json ${V}/branching-union.views.json --delta 0.1)
vdrr_add_render_regression(branching-union-no-exclusion ${S}/branching-union.scene.json ${V}/branching-union.views.json
  --delta 0.1 --no-exclusion)
vdrr_add_render_regression(six-tubes ${S}/six-tubes.scene.json ${V}/six-tubes.views.json --delta 0.25)
vdrr_add_render_regression(tubular-flower ${S}/tubular-flower.scene.json ${V}/tubular-flower.views.json --delta 0.2)
vdrr_add_render_regression(lca-small-exact ${S}/lca.scene.json ${V}/lca-small.views.json --method exact)
vdrr_add_render_regression(lca-small-exact-supersampled ${S}/lca.scene.json ${V}/lca-small.views.json --method exact
  --supersampling 3)
vdrr_add_render_regression(tubular-flower-exact ${S}/tubular-flower.scene.json ${V}/tubular-flower.views.json --method exact)
vdrr_add_render_regression(lca-small-voxel ${S}/lca.scene.json ${V}/lca-small.views.json --method voxel --voxel-size 0.5)

# The same render with one work unit is bit-identical to the two-unit one above (tolerance 0).
add_test(NAME Regression.lca-small.one-thread
  COMMAND ${VDRR_ITK_TEST_DRIVER}
    --compare ${VDRR_REGRESSION_DIR}/lca-small-1/line-integrals.mha ${VDRR_REGRESSION_DIR}/lca-small/line-integrals.mha
    --compareIntensityTolerance 0 --compareNumberOfPixelsTolerance 0 --compareRadiusTolerance 0
    $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${V}/lca-small.views.json
      -o ${VDRR_REGRESSION_DIR}/lca-small-1 --section-length 0.5 --delta 0.2 --threads 1)
set_tests_properties(Regression.lca-small.one-thread PROPERTIES LABELS regression FIXTURES_REQUIRED lca-small)

add_subdirectory(Applications)
add_subdirectory(Accuracy)
add_subdirectory(Materials)
add_subdirectory(Property)
add_subdirectory(BadInput)
add_subdirectory(Formats)
add_subdirectory(Provenance)
add_subdirectory(Dataset)
if(VesselDRR_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif()
if(VesselDRR_BUILD_FUZZERS)
  add_subdirectory(Fuzz)
endif()
