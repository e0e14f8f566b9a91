#include "vdrrXmlDocument.h"

#include "vdrrFileText.h"
#include "vdrrInputError.h"

#include <expat.h>

#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <type_traits>

namespace vdrr
{

namespace
{
/** Builds the element tree from expat's callbacks. They only collect: judging the content waits
 * until the parser is done, so no exception crosses expat's C frames. */
struct XmlTreeBuilder
{
  /** RTK geometries and VTK files nest a few levels deep; a document nested far deeper is
   * refused before its tree (destroyed recursively) could exhaust the stack. */
  static constexpr std::size_t MaximumDepth = 64;

  XML_Parser parser = nullptr;
  XmlElement root;
  std::vector<XmlElement *> open;
  bool complete = false;
  bool tooDeep = false;

  static void Start(void * self, const char * name, const char ** attributes)
  {
    auto & b = *static_cast<XmlTreeBuilder *>(self);
    if (b.open.size() >= MaximumDepth)
    {
      b.tooDeep = true;
      XML_StopParser(b.parser, XML_FALSE);
      return;
    }
    XmlElement * element = &b.root;
    if (!b.open.empty())
    {
      // Only the innermost open element grows, so the pointers to its ancestors stay valid.
      b.open.back()->children.emplace_back();
      element = &b.open.back()->children.back();
    }
    element->name = name;
    for (const char ** a = attributes; a[0] != nullptr; a += 2)
    {
      element->attributes[a[0]] = a[1];
    }
    b.open.push_back(element);
  }

  static void End(void * self, const char *)
  {
    auto & b = *static_cast<XmlTreeBuilder *>(self);
    if (b.open.empty()) // the element refused for its depth was never opened
    {
      return;
    }
    b.open.pop_back();
    b.complete = b.open.empty();
  }

  static void Text(void * self, const char * data, int length)
  {
    auto & b = *static_cast<XmlTreeBuilder *>(self);
    if (!b.open.empty())
    {
      b.open.back()->text.append(data, static_cast<std::size_t>(length));
    }
  }
};

/* The document's element tree, parsed by expat directly. ITK's XMLReader (ITK 5.2) leaks its
 * expat parser whenever a document is malformed (found by Testing/Fuzz/vdrrRtkGeometryXmlFuzzer,
 * which ran out of memory), and does not tell expat where the file ends; here the parser is freed
 * on every path and the whole file is parsed as the final buffer, so truncation is expat's error. */
} // namespace

XmlElement
ReadXmlDocument(const std::string & file, std::size_t maximumBytes)
{
  const std::string text = ReadFileText(file);
  if (text.size() > maximumBytes)
  {
    throw InputError(file,
                     "",
                     "not a readable XML file: larger than " + std::to_string(maximumBytes >> 20) +
                       " MiB, more than such a file needs");
  }
  return ParseXmlText(text, file);
}

XmlElement
ParseXmlText(const std::string & text, const std::string & file)
{
  if (text.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
  {
    throw InputError(file, "", "not a readable XML file: larger than 2 GiB");
  }
  const std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                                             XML_ParserFree);
  if (!parser)
  {
    throw std::bad_alloc();
  }
  XmlTreeBuilder builder;
  builder.parser = parser.get();
  XML_SetUserData(parser.get(), &builder);
  XML_SetElementHandler(parser.get(), &XmlTreeBuilder::Start, &XmlTreeBuilder::End);
  XML_SetCharacterDataHandler(parser.get(), &XmlTreeBuilder::Text);
  if (XML_Parse(parser.get(), text.data(), static_cast<int>(text.size()), 1) == XML_STATUS_ERROR)
  {
    if (builder.tooDeep)
    {
      throw InputError(file,
                       "",
                       "not a readable XML file: elements nested more than " +
                         std::to_string(XmlTreeBuilder::MaximumDepth) + " deep");
    }
    std::ostringstream s;
    s << "not a readable XML file: " << XML_ErrorString(XML_GetErrorCode(parser.get())) << " at line "
      << XML_GetCurrentLineNumber(parser.get()) << ", column " << XML_GetCurrentColumnNumber(parser.get()) + 1;
    throw InputError(file, "", s.str());
  }
  if (!builder.complete)
  {
    throw InputError(file, "", "not a readable XML file: no root element");
  }
  return std::move(builder.root);
}

} // namespace vdrr
