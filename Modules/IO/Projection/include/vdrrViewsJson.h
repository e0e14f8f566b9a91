#ifndef vdrrViewsJson_h
#define vdrrViewsJson_h

#include "vdrrProjectionGeometry.h"

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** Parse a views document (Documentation/Formats.md `*.views.json`, or the `views` block of a scene file).
 * \param document  the JSON object holding `detector` and `views`
 * \param file      file name for error messages
 * \param jsonPath  JSON path of `document` inside the file ("" for a views file, "views" ... as
 *                  the scene reader needs); errors read `file: jsonPath.views[2].carm.sid: ...`
 * `format`, when present, must be "vesseldrr-views/1"; `detector` may be left out only if every
 * view has its own. Unknown keys are refused (with the nearest known key suggested), as is an empty
 * `views` array. Views without a `name` are called `view-000`, `view-001`, ... by index.
 * Throws vdrr::InputError naming file, JSON path and value. */
ProjectionGeometry ParseViewsJson(const nlohmann::json & document,
                                  const std::string & file,
                                  const std::string & jsonPath = "");

/** Read a `*.views.json` file; its top-level `format` is required. */
ProjectionGeometry ReadViewsFile(const std::string & file);

/** The views document for a geometry: C-arm and RTK views keep their angles, others are explicit.
 * Its keys are in the order of Documentation/Formats.md (`format`, `detector`, `views`; each view's `name` first),
 * wherever it is written: a views file, a scene's `views` block, an application's `views.json`. */
nlohmann::ordered_json ViewsToJson(const ProjectionGeometry & geometry);

/** Write a `*.views.json` file with vdrr::WriteJsonFile (atomically, numbers in the shortest form
 * that reads back exactly). Throws std::invalid_argument for a
 * geometry without views. */
void WriteViewsFile(const ProjectionGeometry & geometry, const std::string & file);

} // namespace vdrr

#endif
