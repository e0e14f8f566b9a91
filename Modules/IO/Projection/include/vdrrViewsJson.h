#ifndef vdrrViewsJson_h
#define vdrrViewsJson_h

#include "vdrrProjectionGeometry.h"

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** Parse a views document (FORMATS.md `*.views.json`, or the `views` block of a scene file).
 * \param document  the JSON object holding `detector` and `views`
 * \param file      file name for error messages
 * \param jsonPath  JSON path of `document` inside the file ("" for a views file, "views" ... as
 *                  the scene reader needs); errors read `file: jsonPath.views[2].carm.sid: ...`
 * Throws vdrr::InputError naming file, JSON path and value. */
ProjectionGeometry
ParseViewsJson(const nlohmann::json & document, const std::string & file, const std::string & jsonPath = "");

/** Read a `*.views.json` file. */
ProjectionGeometry
ReadViewsFile(const std::string & file);

/** The views document for a geometry: C-arm and RTK views keep their angles, others are explicit. */
nlohmann::json
ViewsToJson(const ProjectionGeometry & geometry);

/** Write a `*.views.json` file atomically (temporary name, then rename). */
void
WriteViewsFile(const ProjectionGeometry & geometry, const std::string & file);

} // namespace vdrr

#endif
