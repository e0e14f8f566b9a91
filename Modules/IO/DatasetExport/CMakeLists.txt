# IO/DatasetExport: a finished vdrr-dataset folder in the layouts training code loads (vdrr-export):
# WebDataset tar shards (libarchive), nnU-Net v2's raw 2-D dataset, COCO instances with a category
# per vessel (OpenCV's contours), and HDF5 arrays (the HDF5 C library). Built where libarchive and
# HDF5 are found (Debian's libarchive-dev and libhdf5-dev; Tools/run installs them).
find_package(LibArchive QUIET)
find_package(HDF5 QUIET COMPONENTS C)
if(NOT LibArchive_FOUND OR NOT HDF5_FOUND)
  message(STATUS "vdrr-export: not built (libarchive found: ${LibArchive_FOUND}, HDF5 found: ${HDF5_FOUND})")
  set(VDRR_HAVE_DATASET_EXPORT OFF CACHE INTERNAL "")
  return()
endif()
set(VDRR_HAVE_DATASET_EXPORT ON CACHE INTERNAL "vdrr-export is built")
vdrr_add_module(NAME VesselDRRDatasetExport
  SOURCES
    src/vdrrFinishedDataset.cxx
    src/vdrrDatasetExport.cxx
    src/vdrrWebDatasetWriter.cxx
    src/vdrrNnUnetWriter.cxx
    src/vdrrCocoWriter.cxx
    src/vdrrHdf5Writer.cxx
  PUBLIC_DEPENDS VesselDRRAngiogram opencv_core
  PRIVATE_DEPENDS opencv_imgproc opencv_imgcodecs LibArchive::LibArchive ${HDF5_C_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(VesselDRRDatasetExport PUBLIC ${OpenCV_INCLUDE_DIRS} PRIVATE ${HDF5_C_INCLUDE_DIRS})
