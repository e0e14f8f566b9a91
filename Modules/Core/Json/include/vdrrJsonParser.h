#ifndef vdrrJsonParser_h
#define vdrrJsonParser_h

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** Parse the text of a JSON file more strictly than nlohmann does: a key given twice in one object
 * is an error naming the object's JSON path (nlohmann would keep the last), and so is a number
 * beyond the range of a double such as 1e400 (naming the member or element). Syntax errors read
 * `file: invalid JSON: parse error at line L, column C: ...`. Throws vdrr::InputError. The one
 * parser of every format (views, scenes, manifests, settings). */
nlohmann::json ParseJsonText(const std::string & text, const std::string & file);

/** A JSON file read and parsed by ParseJsonText; a directory, a file that cannot be opened or read
 * is an InputError naming it. Shared by every JSON reader (views, scenes, manifests, settings). */
nlohmann::json ReadJsonFile(const std::string & file);

} // namespace vdrr

#endif
