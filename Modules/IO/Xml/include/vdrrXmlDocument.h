#ifndef vdrrXmlDocument_h
#define vdrrXmlDocument_h

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace vdrr
{

/** An XML element as the project's readers need one (RTK geometries, VTK XML polydata): its
 * attributes, its character data kept in one piece, and its child elements in document order. */
struct XmlElement
{
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<XmlElement> children;
};

/** The element tree of an XML file, parsed by expat directly. ITK 5.2's XMLReader leaks its expat
 * parser whenever a document is malformed (found by Testing/Fuzz/vdrrRtkGeometryXmlFuzzer, which
 * ran out of memory) and does not tell expat where the file ends; here the parser is freed on
 * every path and the whole file is parsed as the final buffer, so truncation is expat's error.
 * Throws vdrr::InputError naming the file: unreadable, larger than `maximumBytes`, not well-formed
 * (expat's message, line and column), nested more than 64 deep, or without a root element. */
XmlElement ReadXmlDocument(const std::string & file, std::size_t maximumBytes = std::size_t(64) << 20);

/** The same for a document already in memory; `file` names it in the messages. */
XmlElement ParseXmlText(const std::string & text, const std::string & file);

} // namespace vdrr

#endif
