# Core/Json: the one JSON layer every format shares. A strict parser (a key given twice or a number
# beyond a double is an error with its JSON path), the diagnostics of every reader's one-line
# messages (paths, quoted values, "did you mean"), one typed reader (values, and an object's
# members), and one writer that keeps each format's key order (nlohmann::ordered_json) and reads back exactly.
vdrr_add_module(NAME VesselDRRJson
  SOURCES src/vdrrJsonParser.cxx src/vdrrJsonValueReader.cxx src/vdrrJsonWriter.cxx
  PUBLIC_DEPENDS VesselDRRCommon Eigen3::Eigen nlohmann_json::nlohmann_json)
if(VesselDRR_BUILD_TESTING)
  add_subdirectory(test)
endif()
