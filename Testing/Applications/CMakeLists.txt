# Application-level tests: outputs written as documented, geometry round trips through the files
# the renderer writes, and bad input failing with one line, a non-zero exit and no output.
set(S ${PROJECT_SOURCE_DIR}/Data/Scenes)
set(V ${PROJECT_SOURCE_DIR}/Data/Views)
set(T ${PROJECT_SOURCE_DIR}/Testing/Data)
set(OUT ${CMAKE_CURRENT_BINARY_DIR})

# vdrr-render writes the documented output set.
add_test(NAME Render.OutputSet
  COMMAND ${CMAKE_COMMAND} -DOUT=${OUT}/output-set
    "-DCOMMAND=$<TARGET_FILE:vdrr-render>;${S}/lca.scene.json;--views;${V}/lca-small.views.json;--delta;0.3;-o;${OUT}/output-set"
    "-DEXPECT_FILES=line-integrals.mha;intensity.mha;view-000.png;view-001.png;views.json;geometry.xml"
    "-DEXPECT_STDOUT=^vdrr-render: 2 views, 32768 pixels, [0-9]+ sections, [0-9]+ samples tested, [0-9]+ accepted, [0-9.]+ s"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckRun.cmake)
set_tests_properties(Render.OutputSet PROPERTIES LABELS app FIXTURES_SETUP output-set)

# The geometry written beside the images reproduces them: views.json exactly, RTK's XML to 1e-5.
add_test(NAME Render.ViewsJsonRoundTrip
  COMMAND ${VDRR_ITK_TEST_DRIVER}
    --compare ${OUT}/from-views-json/line-integrals.mha ${OUT}/output-set/line-integrals.mha
    --compareIntensityTolerance 0 --compareNumberOfPixelsTolerance 0 --compareRadiusTolerance 0
    $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${OUT}/output-set/views.json --delta 0.3
      -o ${OUT}/from-views-json)
add_test(NAME Render.RtkGeometryRoundTrip
  COMMAND ${VDRR_ITK_TEST_DRIVER}
    --compare ${OUT}/from-rtk-xml/line-integrals.mha ${OUT}/output-set/line-integrals.mha
    --compareIntensityTolerance 1e-5 --compareNumberOfPixelsTolerance 0 --compareRadiusTolerance 0
    $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --rtk-geometry ${OUT}/output-set/geometry.xml
      --detector-size 128 128 --detector-spacing 1.6 1.6 --delta 0.3 -o ${OUT}/from-rtk-xml)
set_tests_properties(Render.ViewsJsonRoundTrip Render.RtkGeometryRoundTrip PROPERTIES
  LABELS app FIXTURES_REQUIRED output-set)

# Views may come from the scene file itself.
add_test(NAME Render.SceneEmbeddedViews
  COMMAND ${CMAKE_COMMAND} -DOUT=${OUT}/embedded
    "-DCOMMAND=$<TARGET_FILE:vdrr-render>;${T}/embedded-views.scene.json;--delta;0.2;-o;${OUT}/embedded"
    "-DEXPECT_FILES=line-integrals.mha;intensity.mha;view-000.png;views.json;geometry.xml"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckRun.cmake)
set_tests_properties(Render.SceneEmbeddedViews PROPERTIES LABELS app)

# vdrr-inspect: the summary table and the profile CSV.
add_test(NAME Inspect.Summary COMMAND vdrr-inspect ${S}/lca.scene.json)
set_tests_properties(Inspect.Summary PROPERTIES LABELS app
  PASS_REGULAR_EXPRESSION "1 objects, [0-9]+ cylinders, [0-9]+ sections at d = 0.5 mm\nobject,cylinder,mu,length_mm,sections,min_x")
add_test(NAME Inspect.Profile COMMAND vdrr-inspect ${S}/six-tubes.scene.json --profile 10)
set_tests_properties(Inspect.Profile PROPERTIES LABELS app
  PASS_REGULAR_EXPRESSION "^object,cylinder,z,u,radius\n[^,]+,[^,]+,0,0,8\n")

# Bad input: one line naming the file and the field, exit status 1, nothing written.
function(vdrr_add_failure_test name regex)
  add_test(NAME Failure.${name}
    COMMAND ${CMAKE_COMMAND} -DOUT=${OUT}/failure-${name} -DEXPECT_FAILURE=1 "-DEXPECT_STDERR=${regex}"
      "-DCOMMAND=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckRun.cmake)
  set_tests_properties(Failure.${name} PROPERTIES LABELS app)
endfunction()
vdrr_add_failure_test(MissingMu "missing-mu.scene.json: objects\\[0\\].cylinders\\[0\\].mu"
  $<TARGET_FILE:vdrr-render> ${T}/missing-mu.scene.json --views ${V}/lca-small.views.json -o ${OUT}/failure-MissingMu)
vdrr_add_failure_test(NegativeSid "bad-sid.views.json: views\\[1\\].carm.sid"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${T}/bad-sid.views.json -o ${OUT}/failure-NegativeSid)
vdrr_add_failure_test(NoViews "views"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json -o ${OUT}/failure-NoViews)
vdrr_add_failure_test(AbsurdDelta "--delta 1e-05 would test about"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${V}/lca-small.views.json --delta 0.00001 -o ${OUT}/failure-AbsurdDelta)
vdrr_add_failure_test(AbsurdVoxels "more than --max-memory 8 GB; raise --voxel-size"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${V}/lca-small.views.json --method voxel --voxel-size 0.01
    -o ${OUT}/failure-AbsurdVoxels)
vdrr_add_failure_test(AbsurdDetector "GB of images\\), more than --max-memory"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --rtk-geometry ${T}/../../Modules/IO/Projection/test/Data/rtk-circular-2.xml
    --detector-size 1000000 1000000 -o ${OUT}/failure-AbsurdDetector)
vdrr_add_failure_test(NegativeDelta "--delta: expected a positive number, got -1"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --views ${V}/lca-small.views.json --delta -1 -o ${OUT}/failure-NegativeDelta)

# vdrr-render and vdrr-inspect read an SWC tree without a units header when --swc-units says it;
# --mu and --swc-units are refused where they do not apply.
add_test(NAME Render.SwcUnitsOption
  COMMAND ${CMAKE_COMMAND} -DOUT=${OUT}/swc-units
    "-DCOMMAND=$<TARGET_FILE:vdrr-render>;${T}/BadInput/swc-no-units.swc;--swc-units;mm;--views;${V}/lca-small.views.json;--method;exact;-o;${OUT}/swc-units"
    "-DEXPECT_FILES=line-integrals.mha;intensity.mha;view-000.png;view-001.png;views.json;geometry.xml"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckRun.cmake)
add_test(NAME Inspect.SwcUnitsOption COMMAND vdrr-inspect ${T}/BadInput/swc-no-units.swc --swc-units um --mu 0.05)
set_tests_properties(Inspect.SwcUnitsOption PROPERTIES LABELS app
  PASS_REGULAR_EXPRESSION "1 objects, 1 cylinders, [0-9]+ sections at d = 0.5 mm\nobject,cylinder,mu,length_mm,sections,min_x[^\n]*\n[^,]+,[^,]+,0.05,")
set_tests_properties(Render.SwcUnitsOption PROPERTIES LABELS app)
vdrr_add_failure_test(SwcUnitsNotSwc "--swc-units: the input is not an SWC file"
  $<TARGET_FILE:vdrr-render> ${S}/lca.scene.json --swc-units mm --views ${V}/lca-small.views.json -o ${OUT}/failure-SwcUnitsNotSwc)
vdrr_add_failure_test(MuForSceneFile "--mu: a scene file has its own mu"
  $<TARGET_FILE:vdrr-inspect> ${S}/lca.scene.json --mu 0.1)
vdrr_add_failure_test(SwcUnitsUnknown "--swc-units: expected mm or um, got 'furlong'"
  $<TARGET_FILE:vdrr-render> ${T}/BadInput/swc-no-units.swc --swc-units furlong --views ${V}/lca-small.views.json -o ${OUT}/failure-SwcUnitsUnknown)
