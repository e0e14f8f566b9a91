# Datasets split over processes (issue 14): shards in turn and at once, MPI, killed shards and
# ranks, --merge, several batches at once in one process (--workers); each the single run byte for
# byte (CheckDatasetSplit.sh). The MPI tests need
# vdrr-dataset built with MPI and mpirun (Debian's openmpi-bin); they run on loopback only.
find_program(VDRR_BASH bash REQUIRED)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/CheckDatasetSplit.sh)
set(manifest ${PROJECT_SOURCE_DIR}/Testing/Data/shards.dataset.json)
set(work ${CMAKE_CURRENT_BINARY_DIR}/split)
find_program(VDRR_MPIRUN mpirun)
set(scenarios workers shards-in-turn shards-at-once slurm-array killed-shard merge)
if(VDRR_DATASET_WITH_MPI AND VDRR_MPIRUN)
  list(APPEND scenarios mpi mpi-bad-input killed-rank)
else()
  message(STATUS "Dataset.Mpi* tests: skipped (vdrr-dataset without MPI, or no mpirun)")
endif()
add_test(NAME Dataset.SplitReference
  COMMAND ${VDRR_BASH} ${script} reference $<TARGET_FILE:vdrr-dataset> ${manifest} ${work})
set_tests_properties(Dataset.SplitReference PROPERTIES LABELS "app;dataset" FIXTURES_SETUP dataset-split-reference)
foreach(scenario IN LISTS scenarios)
  string(REPLACE "-" ";" words ${scenario})
  set(name "")
  foreach(word IN LISTS words)
    string(SUBSTRING ${word} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${word} 1 -1 rest)
    string(APPEND name ${first}${rest})
  endforeach()
  add_test(NAME Dataset.Split${name}
    COMMAND ${VDRR_BASH} ${script} ${scenario} $<TARGET_FILE:vdrr-dataset> ${manifest} ${work} "${VDRR_MPIRUN}")
  set_tests_properties(Dataset.Split${name} PROPERTIES LABELS "app;dataset" TIMEOUT 300
    FIXTURES_REQUIRED dataset-split-reference)
endforeach()

# The same for a manifest that draws its imaging per view (imaging_ranges_per "view"): each view
# rendered on its own, and still the single run byte for byte however it is split.
set(per_view_manifest ${PROJECT_SOURCE_DIR}/Testing/Data/shards-per-view.dataset.json)
set(per_view_work ${CMAKE_CURRENT_BINARY_DIR}/split-per-view)
add_test(NAME Dataset.PerViewReference
  COMMAND ${VDRR_BASH} ${script} reference $<TARGET_FILE:vdrr-dataset> ${per_view_manifest} ${per_view_work})
set_tests_properties(Dataset.PerViewReference PROPERTIES LABELS "app;dataset" FIXTURES_SETUP dataset-per-view-reference)
foreach(pair Workers:workers ShardsAtOnce:shards-at-once KilledShard:killed-shard Draws:per-view-draws)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 name)
  list(GET pair 1 scenario)
  add_test(NAME Dataset.PerView${name}
    COMMAND ${VDRR_BASH} ${script} ${scenario} $<TARGET_FILE:vdrr-dataset> ${per_view_manifest} ${per_view_work})
  set_tests_properties(Dataset.PerView${name} PROPERTIES LABELS "app;dataset" TIMEOUT 300
    FIXTURES_REQUIRED dataset-per-view-reference)
endforeach()

# vdrr-export's layouts read back by Python's tarfile and json and by h5py (test_exports.py).
if(TARGET vdrr-export)
  find_program(VDRR_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  add_test(NAME Dataset.Exports
    COMMAND ${VDRR_SYSTEM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_exports.py)
  set_tests_properties(Dataset.Exports PROPERTIES LABELS "app;dataset;python" TIMEOUT 300
    ENVIRONMENT "VDRR_DATASET=$<TARGET_FILE:vdrr-dataset>;VDRR_EXPORT=$<TARGET_FILE:vdrr-export>;VDRR_MANIFEST=${manifest};VDRR_WORK=${CMAKE_CURRENT_BINARY_DIR}/exports")
endif()
