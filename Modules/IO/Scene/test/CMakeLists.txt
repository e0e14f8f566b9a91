vdrr_add_gtest(NAME VesselDRRSceneIOTests
  SOURCES vdrrSceneJsonTest.cxx
  LIBS VesselDRRSceneIO)
# The module's own small scene files (the Documentation/Formats.md example and a rich scene).
target_compile_definitions(VesselDRRSceneIOTests PRIVATE
  VDRR_SCENE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/Data")
