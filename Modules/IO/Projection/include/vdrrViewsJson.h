#ifndef vdrrViewsJson_h
#define vdrrViewsJson_h

#include "vdrrProjectionGeometry.h"

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** Parse the text of a JSON file more strictly than nlohmann does: a key given twice in one object
 * is an error naming the object's JSON path (nlohmann would keep the last), and so is a number
 * beyond the range of a double such as 1e400 (naming the member or element). Syntax errors read
 * `file: invalid JSON: parse error at line L, column C: ...`. Throws vdrr::InputError. Shared by
 * the views and scene readers. */
nlohmann::json ParseJsonText(const std::string & text, const std::string & file);

/** A JSON file read and parsed by ParseJsonText; a directory, a file that cannot be opened or read
 * is an InputError naming it. Shared by every JSON reader (views, scenes, manifests, settings). */
nlohmann::json ReadJsonFile(const std::string & file);

/** Parse a views document (FORMATS.md `*.views.json`, or the `views` block of a scene file).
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

/** The views document for a geometry: C-arm and RTK views keep their angles, others are explicit. */
nlohmann::json ViewsToJson(const ProjectionGeometry & geometry);

/** Write a `*.views.json` file atomically (temporary name, then rename), keys in the order of
 * FORMATS.md, numbers in the shortest form that reads back exactly. Throws std::invalid_argument for a
 * geometry without views. */
void WriteViewsFile(const ProjectionGeometry & geometry, const std::string & file);

} // namespace vdrr

#endif
