# The bad-input corpus (Testing/Data/BadInput, one row per file in expected.tsv): every file, through
# every application its row lists, must fail with exit status 1 and one line on stderr naming the file
# and the field, and write nothing, neither into a fresh output directory nor into an existing one.
# One test per file and application, so that a failure names the file.
#
# expected.tsv: file<TAB>regex<TAB>applications[<TAB>arguments], the regex a POSIX extended one that
# the whole line on stderr must match, the applications `render` and/or `inspect`, the arguments
# added to the command line. How a file is given depends on its ending (RunBadInput.sh): *.views.json
# as --views and *.xml as --rtk-geometry, with Data/Scenes/lca.scene.json as the scene; anything else
# as the scene, with Data/Views/lca-small.views.json as the views.
find_program(VDRR_BASH bash REQUIRED)
set(corpus ${PROJECT_SOURCE_DIR}/Testing/Data/BadInput)
set(manifest ${corpus}/expected.tsv)
set(runner ${CMAKE_CURRENT_SOURCE_DIR}/RunBadInput.sh)
set(work ${CMAKE_CURRENT_BINARY_DIR})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${manifest})

# expected.tsv files hold regexes with brackets and semicolons, which a CMake list would not keep
# apart: vdrr_read_expected_rows masks them while the rows are a list (comments and blank lines
# dropped), vdrr_unmask_regex restores a regex taken from a row.
function(vdrr_read_expected_rows tsv out)
  file(READ ${tsv} text)
  string(REPLACE "[" "<OPEN>" text "${text}")
  string(REPLACE "]" "<CLOSE>" text "${text}")
  string(REPLACE ";" "<SEMI>" text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  set(rows)
  foreach(line IN LISTS lines)
    if(NOT line STREQUAL "" AND NOT line MATCHES "^#")
      list(APPEND rows "${line}")
    endif()
  endforeach()
  set(${out} "${rows}" PARENT_SCOPE)
endfunction()
function(vdrr_unmask_regex var)
  string(REPLACE "<OPEN>" "[" value "${${var}}")
  string(REPLACE "<CLOSE>" "]" value "${value}")
  string(REPLACE "<SEMI>" "\\;" value "${value}")
  set(${var} "${value}" PARENT_SCOPE)
endfunction()
# Every file of a corpus directory has its row in the directory's expected.tsv.
function(vdrr_check_corpus_listed directory listed)
  file(GLOB present RELATIVE ${directory} ${directory}/*)
  list(REMOVE_ITEM present expected.tsv)
  foreach(file IN LISTS present)
    if(NOT file IN_LIST listed)
      message(FATAL_ERROR "${directory}/${file} has no row in ${directory}/expected.tsv")
    endif()
  endforeach()
endfunction()

vdrr_read_expected_rows(${manifest} rows)
set(listed)
foreach(row IN LISTS rows)
  if(NOT row MATCHES "^([^\t]+)\t([^\t]+)\t([^\t]+)")
    message(FATAL_ERROR "${manifest}: malformed row (file<TAB>regex<TAB>applications[<TAB>arguments]): ${row}")
  endif()
  set(file ${CMAKE_MATCH_1})
  string(REPLACE "," ";" apps "${CMAKE_MATCH_3}")
  if(NOT EXISTS ${corpus}/${file})
    message(FATAL_ERROR "${manifest}: ${file} is not in ${corpus}")
  endif()
  list(APPEND listed ${file})
  foreach(app IN LISTS apps)
    set(name BadInput.${app}.${file})
    add_test(NAME ${name}
      COMMAND ${VDRR_BASH} ${runner} row ${manifest} ${file} ${app} $<TARGET_FILE:vdrr-render>
        $<TARGET_FILE:vdrr-inspect> ${PROJECT_SOURCE_DIR} ${work}/${app}/${file})
    set_tests_properties(${name} PROPERTIES LABELS badinput)
  endforeach()
endforeach()

# Every file of the corpus has its expected error.
vdrr_check_corpus_listed(${corpus} "${listed}")

# Command-line mistakes: one line `<program>: error: ...`, exit status 1, nothing written.
set(scene ${PROJECT_SOURCE_DIR}/Data/Scenes/lca.scene.json)
set(views ${PROJECT_SOURCE_DIR}/Data/Views/lca-small.views.json)
function(vdrr_add_usage_test name regex)
  add_test(NAME BadInput.usage.${name}
    COMMAND ${VDRR_BASH} ${runner} command "${regex}" ${work}/usage/${name} -- ${ARGN})
  set_tests_properties(BadInput.usage.${name} PROPERTIES LABELS badinput)
endfunction()
set(render $<TARGET_FILE:vdrr-render>)
set(inspect $<TARGET_FILE:vdrr-inspect>)
vdrr_add_usage_test(render-unknown-option "^vdrr-render: error: .*--frobnicate"
  ${render} ${scene} --views ${views} --frobnicate -o @OUT@)
vdrr_add_usage_test(render-missing-value "^vdrr-render: error: .*--delta"
  ${render} ${scene} --views ${views} -o @OUT@ --delta)
vdrr_add_usage_test(render-negative-threads "^vdrr-render: error: .*--threads.*-1"
  ${render} ${scene} --views ${views} --threads -1 -o @OUT@)
vdrr_add_usage_test(render-delta-not-a-number "^vdrr-render: error: .*--delta.*abc"
  ${render} ${scene} --views ${views} --delta abc -o @OUT@)
vdrr_add_usage_test(render-missing-output "^vdrr-render: error: .*--output"
  ${render} ${scene} --views ${views})
vdrr_add_usage_test(render-missing-scene-file "^vdrr-render: error: .*no-such\\.scene\\.json"
  ${render} ${work}/no-such.scene.json --views ${views} -o @OUT@)
vdrr_add_usage_test(render-scene-is-directory "^vdrr-render: error: .*BadInput"
  ${render} ${PROJECT_SOURCE_DIR}/Testing/Data/BadInput --views ${views} -o @OUT@)
vdrr_add_usage_test(render-detector-size-one-value "^vdrr-render: error: .*--detector-size"
  ${render} ${scene} --rtk-geometry ${PROJECT_SOURCE_DIR}/Modules/IO/Projection/test/Data/rtk-circular-2.xml
    --detector-size 128 -o @OUT@)
vdrr_add_usage_test(render-detector-size-zero "^vdrr-render: error: --detector-size: expected two positive integers \\(columns rows\\), got 0 0"
  ${render} ${scene} --rtk-geometry ${PROJECT_SOURCE_DIR}/Modules/IO/Projection/test/Data/rtk-circular-2.xml
    --detector-size 0 0 -o @OUT@)
vdrr_add_usage_test(render-detector-spacing-negative "^vdrr-render: error: --detector-spacing: expected two positive numbers in mm, got -1 1"
  ${render} ${scene} --rtk-geometry ${PROJECT_SOURCE_DIR}/Modules/IO/Projection/test/Data/rtk-circular-2.xml
    --detector-spacing -1 1 -o @OUT@)
vdrr_add_usage_test(render-views-and-rtk "^vdrr-render: error: .*--views and --rtk-geometry"
  ${render} ${scene} --views ${views} --rtk-geometry ${PROJECT_SOURCE_DIR}/Modules/IO/Projection/test/Data/rtk-circular-2.xml
    -o @OUT@)
vdrr_add_usage_test(render-max-samples "^vdrr-render: error: .*more than --max-samples 1000"
  ${render} ${scene} --views ${views} --max-samples 1000 -o @OUT@)
vdrr_add_usage_test(inspect-unknown-option "^vdrr-inspect: error: .*--frobnicate"
  ${inspect} ${scene} --frobnicate)
vdrr_add_usage_test(inspect-profile-not-a-number "^vdrr-inspect: error: .*--profile.*abc"
  ${inspect} ${scene} --profile abc)
vdrr_add_usage_test(inspect-profile-step-absurd "^vdrr-inspect: error: --profile 1e-12 would print about .* rows, more than 1e\\+07; raise --profile"
  ${inspect} ${scene} --profile 1e-12)
vdrr_add_usage_test(inspect-no-scene "^vdrr-inspect: error: .*scene"
  ${inspect})

# --help is not an error: exit 0 and the usage on stdout.
add_test(NAME BadInput.usage.render-help COMMAND ${render} --help)
add_test(NAME BadInput.usage.inspect-help COMMAND ${inspect} --help)
set_tests_properties(BadInput.usage.render-help BadInput.usage.inspect-help PROPERTIES LABELS badinput
  PASS_REGULAR_EXPRESSION "Usage:")

# Bad dataset manifests and imaging settings (Testing/Data/BadManifests, one row per file in its
# expected.tsv: file<TAB>regex): vdrr-dataset reads *.dataset.json, vdrr-angiogram --settings reads
# *.settings.json; each must fail with one line naming the file and the JSON path, and write nothing.
set(bad_manifests ${PROJECT_SOURCE_DIR}/Testing/Data/BadManifests)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${bad_manifests}/expected.tsv)
vdrr_read_expected_rows(${bad_manifests}/expected.tsv manifest_rows)
set(listed_manifests)
foreach(row IN LISTS manifest_rows)
  if(NOT row MATCHES "^([^\t]+)\t(.+)$")
    message(FATAL_ERROR "${bad_manifests}/expected.tsv: malformed row (file<TAB>regex): ${row}")
  endif()
  set(file ${CMAKE_MATCH_1})
  set(regex "${CMAKE_MATCH_2}")
  vdrr_unmask_regex(regex)
  list(APPEND listed_manifests ${file})
  if(file MATCHES "\\.dataset\\.json$")
    set(command $<TARGET_FILE:vdrr-dataset> ${bad_manifests}/${file} -o @OUT@)
  else()
    set(command $<TARGET_FILE:vdrr-angiogram> ${scene} --views ${views} --settings ${bad_manifests}/${file} -o @OUT@)
  endif()
  add_test(NAME BadInput.manifest.${file}
    COMMAND ${VDRR_BASH} ${runner} command "^(vdrr-dataset|vdrr-angiogram): error: .*${regex}" ${work}/manifest/${file} --
      ${command})
  set_tests_properties(BadInput.manifest.${file} PROPERTIES LABELS badinput)
endforeach()
vdrr_check_corpus_listed(${bad_manifests} "${listed_manifests}")
