# Command-line applications. Each is a thin main over the libraries; Common holds what they share
# (one-line error handling, loading scenes and views, writing output sets); the progress bar is
# Modules/Core/Progress.
add_library(VesselDRRApplicationCommon STATIC Common/vdrrApplication.cxx)
target_include_directories(VesselDRRApplicationCommon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Common)
target_link_libraries(VesselDRRApplicationCommon PUBLIC
  VesselDRRProjectors VesselDRRSceneIO VesselDRRVesselIO VesselDRRProjectionIO VesselDRRProgress CLI11::CLI11 ${ITK_LIBRARIES})
target_compile_options(VesselDRRApplicationCommon PRIVATE -Wall -Wextra -Wpedantic)

function(vdrr_add_application name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE VesselDRRApplicationCommon)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

vdrr_add_application(vdrr-render Render/vdrrRender.cxx)
vdrr_add_application(vdrr-inspect Inspect/vdrrInspect.cxx)
vdrr_add_application(vdrr-bench Bench/vdrrBench.cxx)
vdrr_add_application(vdrr-convert Convert/vdrrConvert.cxx)
target_compile_definitions(vdrr-bench PRIVATE VDRR_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")

vdrr_add_application(vdrr-generate Generate/vdrrGenerate.cxx)
target_link_libraries(vdrr-generate PRIVATE VesselDRRTreeGenerator)
vdrr_add_application(vdrr-compare Compare/vdrrCompare.cxx)
target_link_libraries(vdrr-compare PRIVATE VesselDRRComparison)
vdrr_add_application(vdrr-angiogram Angiogram/vdrrAngiogram.cxx)
target_sources(vdrr-angiogram PRIVATE Angiogram/vdrrAngiogramSettingsOptions.cxx)
target_link_libraries(vdrr-angiogram PRIVATE VesselDRRAngiogram)
vdrr_add_application(vdrr-dataset Dataset/vdrrDataset.cxx)
target_link_libraries(vdrr-dataset PRIVATE VesselDRRAngiogram)
# MPI where it is found (Debian's libopenmpi-dev): mpirun -np K vdrr-dataset hands batches out to
# the ranks (Dataset/vdrrDatasetMpi.h). Without it vdrr-dataset still runs shards (--shard I/N).
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  target_sources(vdrr-dataset PRIVATE Dataset/vdrrDatasetMpi.cxx)
  target_link_libraries(vdrr-dataset PRIVATE MPI::MPI_CXX)
  target_compile_definitions(vdrr-dataset PRIVATE VDRR_WITH_MPI)
  message(STATUS "vdrr-dataset: MPI ${MPI_CXX_VERSION} found, mpirun runs are built")
else()
  message(STATUS "vdrr-dataset: MPI not found (libopenmpi-dev), built without mpirun runs")
endif()
set(VDRR_DATASET_WITH_MPI ${MPI_CXX_FOUND} CACHE INTERNAL "vdrr-dataset is built with MPI")
if(VDRR_HAVE_DATASET_EXPORT)
  vdrr_add_application(vdrr-export Export/vdrrExport.cxx)
  target_link_libraries(vdrr-export PRIVATE VesselDRRDatasetExport)
endif()
vdrr_add_application(vdrr-views Views/vdrrViews.cxx)
