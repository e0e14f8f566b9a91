#ifndef vdrrJsonWriter_h
#define vdrrJsonWriter_h

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** The one way every file format is written, so that what the applications write looks the same
 * everywhere and reads back exactly. Documents are nlohmann::ordered_json, built by each format in
 * the key order its specification gives (Documentation/Formats.md): nlohmann::json would sort the keys. */

/** The text of a document: objects indented by two, arrays of scalars on one line ([x, y, z],
 * [s, r]) as people write them, numbers in nlohmann's shortest form that reads back to the same
 * double; ends with a newline. */
std::string JsonText(const nlohmann::ordered_json & document);

/** Write JsonText(document) to `file` atomically (a temporary name, then a rename), so that no
 * half-written file is ever left. */
void WriteJsonFile(const nlohmann::ordered_json & document, const std::string & file);

} // namespace vdrr

#endif
