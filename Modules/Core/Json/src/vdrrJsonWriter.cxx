#include "vdrrJsonWriter.h"

#include "vdrrAtomicFile.h"
#include "vdrrJsonDiagnostics.h"

#include <algorithm>

namespace vdrr
{

namespace
{

/** Pretty-print with arrays of scalars on one line ([x, y, z], [s, r]), the way people write
 * scene files, and everything else indented. Numbers are nlohmann's shortest exact form. */
void
Print(const nlohmann::ordered_json & value, int indent, std::string & out)
{
  const auto pad = [&](int n) { out.append(static_cast<std::size_t>(n), ' '); };
  if (value.is_object() && !value.empty())
  {
    out += "{\n";
    std::size_t i = 0;
    for (const auto & item : value.items())
    {
      pad(indent + 2);
      out += JsonQuoted(item.key()) + ": ";
      Print(item.value(), indent + 2, out);
      out += ++i < value.size() ? ",\n" : "\n";
    }
    pad(indent);
    out += "}";
  }
  else if (value.is_array() && !value.empty())
  {
    const bool flat =
      std::none_of(value.begin(), value.end(), [](const nlohmann::ordered_json & e) { return e.is_structured(); });
    out += flat ? "[" : "[\n";
    for (std::size_t i = 0; i < value.size(); ++i)
    {
      if (!flat)
      {
        pad(indent + 2);
      }
      Print(value[i], indent + 2, out);
      if (i + 1 < value.size())
      {
        out += flat ? ", " : ",\n";
      }
    }
    if (!flat)
    {
      out += "\n";
      pad(indent);
    }
    out += "]";
  }
  else
  {
    out += value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }
}

} // namespace

std::string
JsonText(const nlohmann::ordered_json & document)
{
  std::string text;
  Print(document, 0, text);
  return text + "\n";
}

void
WriteJsonFile(const nlohmann::ordered_json & document, const std::string & file)
{
  WriteTextFileAtomically(file, JsonText(document));
}

} // namespace vdrr
