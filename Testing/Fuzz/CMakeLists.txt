# libFuzzer targets, one per reader, and a ctest per target (label `fuzz`) that fuzzes it for
# VDRR_FUZZ_SECONDS on its corpus. Built only with -DVesselDRR_BUILD_FUZZERS=ON (clang): see
# CMake/VesselDRRSanitizers.cmake, and `Tools/run fuzz`, which builds just these targets.
#
# corpus/<target>/ in the source tree holds the seeds (files of the project's own data) and every
# input that once crashed a reader (named crash-*, kept as regressions: each fuzz run starts by
# running them). A run writes the inputs it finds to the build tree's corpus/<target>/ and any crash
# to artifacts/<target>/, never to the source tree.
#
# CI runs 20 s per target; for a real local search use a minute or more:
#   cmake -B build-fuzz -DVDRR_FUZZ_SECONDS=60 && ctest --test-dir build-fuzz -L fuzz
set(VDRR_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz test fuzzes its target (ctest -L fuzz); 60 or more locally")
set(VDRR_FUZZ_OPTIONS -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
  CACHE STRING "libFuzzer options of the fuzz tests")

add_custom_target(vdrr-fuzzers COMMENT "The libFuzzer targets (Testing/Fuzz)")

# vdrr_add_fuzzer(<name> SOURCES ... LIBS ... [DICT file]): the executable <name> and the test Fuzz.<name>.
function(vdrr_add_fuzzer name)
  cmake_parse_arguments(F "" "DICT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(vdrr-fuzzers ${name})

  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  set(artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts/${name})
  file(MAKE_DIRECTORY ${found} ${artifacts})
  set(dict "")
  if(F_DICT)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT})
  endif()
  # The first corpus directory is the one libFuzzer writes to.
  add_test(NAME Fuzz.${name}
    COMMAND ${name} -max_total_time=${VDRR_FUZZ_SECONDS} ${VDRR_FUZZ_OPTIONS}
      -artifact_prefix=${artifacts}/ ${dict} ${found} ${seeds}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  math(EXPR timeout "${VDRR_FUZZ_SECONDS} + 300")
  set_tests_properties(Fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

vdrr_add_fuzzer(vdrrSceneJsonFuzzer SOURCES vdrrSceneJsonFuzzer.cxx LIBS VesselDRRSceneIO DICT json.dict)
vdrr_add_fuzzer(vdrrViewsJsonFuzzer SOURCES vdrrViewsJsonFuzzer.cxx LIBS VesselDRRProjectionIO VesselDRRGeometry DICT json.dict)
vdrr_add_fuzzer(vdrrRtkGeometryXmlFuzzer SOURCES vdrrRtkGeometryXmlFuzzer.cxx LIBS VesselDRRProjectionIO VesselDRRGeometry DICT rtk-xml.dict)

# The vessel-tree formats (Modules/IO/VesselFormats).
vdrr_add_fuzzer(vdrrTreFuzzer SOURCES vdrrTreFuzzer.cxx LIBS VesselDRRVesselIO)
vdrr_add_fuzzer(vdrrSwcFuzzer SOURCES vdrrSwcFuzzer.cxx LIBS VesselDRRVesselIO)
vdrr_add_fuzzer(vdrrCsvFuzzer SOURCES vdrrCsvFuzzer.cxx LIBS VesselDRRVesselIO)
vdrr_add_fuzzer(vdrrVtkFuzzer SOURCES vdrrVtkFuzzer.cxx LIBS VesselDRRVesselIO)

# Dataset manifests and their imaging settings (Modules/Synthesis/Angiogram).
vdrr_add_fuzzer(vdrrDatasetManifestFuzzer SOURCES vdrrDatasetManifestFuzzer.cxx LIBS VesselDRRAngiogram DICT json.dict)
