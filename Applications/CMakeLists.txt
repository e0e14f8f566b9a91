# Command-line applications. Each is a thin main over the libraries; Common holds what they share
# (one-line error handling, progress bar, loading scenes and views, writing output sets).
add_library(VesselDRRApplicationCommon STATIC Common/vdrrApplication.cxx)
target_include_directories(VesselDRRApplicationCommon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Common)
target_link_libraries(VesselDRRApplicationCommon PUBLIC
  VesselDRRProjectors VesselDRRSceneIO VesselDRRVesselIO VesselDRRProjectionIO CLI11::CLI11 ${ITK_LIBRARIES})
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

# Issue 4 applications; each is added once its module and source exist.
foreach(app generate:Generate/vdrrGenerate.cxx:VesselDRRTreeGenerator
    compare:Compare/vdrrCompare.cxx:VesselDRRComparison
    angiogram:Angiogram/vdrrAngiogram.cxx:VesselDRRAngiogram
    dataset:Dataset/vdrrDataset.cxx:VesselDRRAngiogram)
  string(REPLACE ":" ";" parts ${app})
  list(GET parts 0 name)
  list(GET parts 1 source)
  list(GET parts 2 library)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source} AND TARGET ${library})
    vdrr_add_application(vdrr-${name} ${source})
    target_link_libraries(vdrr-${name} PRIVATE ${library})
  endif()
endforeach()
