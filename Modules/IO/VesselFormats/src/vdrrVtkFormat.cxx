// VTK polyline centrelines, as VMTK (vmtkcenterlines) and many pipelines write them: the legacy
// `.vtk` format (ASCII or BINARY, the classic and the 5.1 cell layouts) and XML `.vtp` (ascii,
// base64 binary and appended data, raw or base64, plain or zlib-compressed). Every line cell is one
// centreline cylinder; the radius is a named point-data array.
#include "vdrrVesselFormats.h"

#include "vdrrFileText.h"
#include "vdrrInputError.h"
#include "vdrrVesselFormatsPrivate.h"
#include "vdrrXmlDocument.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

namespace vdrr
{

namespace
{
using detail::Shown;

/** What a centreline needs from a VTK polydata file, whatever its flavour. */
struct Polylines
{
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::int64_t>> lines;
  std::map<std::string, std::vector<double>> pointArrays; ///< one-component point arrays by name
  std::size_t otherCells = 0;                             ///< vertices, polygons, strips: not centrelines
};

constexpr const char * DefaultRadiusArrays[] = { "MaximumInscribedSphereRadius", "Radius", "radius" };

/** A VTK value type (a legacy lower-case or an XML name), parsed once per array. */
struct VtkType
{
  std::size_t size = 0;
  bool floating = false;
  bool isUnsigned = false;
};

std::optional<VtkType>
ParseVtkType(const std::string & name)
{
  const std::string t = detail::Lower(name);
  VtkType type;
  type.floating = t == "float" || t == "double" || t == "float32" || t == "float64";
  type.isUnsigned = t.rfind("unsigned", 0) == 0 || t.rfind("uint", 0) == 0 || t == "vtktypeuint64";
  if (t == "float" || t == "float32" || t == "int" || t == "unsigned_int" || t == "int32" || t == "uint32")
    type.size = 4;
  else if (t == "double" || t == "float64" || t == "long" || t == "unsigned_long" || t == "vtktypeint64" ||
           t == "vtktypeuint64" || t == "vtkidtype" || t == "int64" || t == "uint64")
    type.size = 8;
  else if (t == "short" || t == "unsigned_short" || t == "int16" || t == "uint16")
    type.size = 2;
  else if (t == "char" || t == "unsigned_char" || t == "bit" || t == "int8" || t == "uint8")
    type.size = 1;
  else
    return std::nullopt;
  return type;
}

/** The `size` bytes at `p`, in the given byte order, as an unsigned integer. */
std::uint64_t
UnsignedBits(const unsigned char * p, std::size_t size, bool bigEndian)
{
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < size; ++i)
  {
    bits = (bits << 8) | p[bigEndian ? i : size - 1 - i];
  }
  return bits;
}

/** One value of `type` at `p` in the given byte order, as a double. */
double
BinaryValue(const unsigned char * p, const VtkType & type, bool bigEndian)
{
  const std::uint64_t bits = UnsignedBits(p, type.size, bigEndian);
  switch (type.size)
  {
    case 1:
      return type.isUnsigned ? static_cast<double>(bits) : static_cast<std::int8_t>(bits);
    case 2:
      return type.isUnsigned ? static_cast<double>(bits) : static_cast<std::int16_t>(bits);
    case 4:
    {
      if (type.floating)
      {
        float f;
        const auto word = static_cast<std::uint32_t>(bits);
        std::memcpy(&f, &word, 4);
        return f;
      }
      return type.isUnsigned ? static_cast<double>(bits) : static_cast<std::int32_t>(bits);
    }
    default:
    {
      if (type.floating)
      {
        double f;
        std::memcpy(&f, &bits, 8);
        return f;
      }
      return type.isUnsigned ? static_cast<double>(bits) : static_cast<double>(static_cast<std::int64_t>(bits));
    }
  }
}

/** A count in a header or attribute (at most 2^31), or nothing. */
std::optional<std::size_t>
CountOf(const std::string & token)
{
  long long n = 0;
  if (!detail::ParseInteger(token, n) || n < 0 || n > (1LL << 31))
  {
    return std::nullopt;
  }
  return static_cast<std::size_t>(n);
}

/** Every value finite, or an error naming the first that is not. */
void
RequireFinite(const std::vector<double> & values, const std::string & file, const std::string & field)
{
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    if (!std::isfinite(values[i]))
    {
      throw InputError(
        file, field, "value " + std::to_string(i) + ": expected a finite number, got " + NumberText(values[i]));
    }
  }
}

/** A point id read as a number; −1 (no point) for anything that is not a whole number in range,
 * so that the check against the number of points names it. Casting a huge double is undefined. */
std::int64_t
IdOf(double value)
{
  return value >= 0 && value < 9.0e15 && value == std::floor(value) ? static_cast<std::int64_t>(value) : -1;
}

/** Cells from a 5.1-style or XML (offsets, connectivity) pair: offsets give each cell's end. */
std::vector<std::vector<std::int64_t>>
CellsFromOffsets(const std::vector<double> & offsets,
                 const std::vector<double> & connectivity,
                 bool leadingZero,
                 const std::string & file,
                 const std::string & field)
{
  std::vector<std::vector<std::int64_t>> cells;
  double begin = 0;
  for (std::size_t i = leadingZero ? 1 : 0; i < offsets.size(); ++i)
  {
    const double end = offsets[i];
    if (!(end >= begin) || end > static_cast<double>(connectivity.size()))
    {
      throw InputError(file, field, "offset " + NumberText(end) + " out of order or past the connectivity");
    }
    std::vector<std::int64_t> cell;
    for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k)
    {
      cell.push_back(IdOf(connectivity[k]));
    }
    cells.push_back(std::move(cell));
    begin = end;
  }
  return cells;
}

/** The legacy format, token by token: ASCII numbers or big-endian BINARY blocks after a keyword line. */
class LegacyReader
{
public:
  LegacyReader(std::string file, std::string text)
    : m_File(std::move(file))
    , m_Text(std::move(text))
  {
  }

  Polylines Read()
  {
    if (Line().rfind("# vtk DataFile Version", 0) != 0)
    {
      Fail("line 1", "expected \"# vtk DataFile Version ...\"");
    }
    Line(); // the title
    const std::string mode = detail::Lower(detail::Trim(Line()));
    if (mode != "ascii" && mode != "binary")
    {
      Fail("line 3", "expected ASCII or BINARY, got " + Shown(mode));
    }
    m_Binary = mode == "binary";
    if (detail::Lower(Token()) != "dataset" || detail::Lower(Token()) != "polydata")
    {
      Fail("DATASET", "expected DATASET POLYDATA (centrelines are polylines)");
    }
    Polylines result;
    bool pointData = false;
    std::size_t tuples = 0;
    for (std::string keyword = Token(); !keyword.empty(); keyword = Token())
    {
      const std::string k = detail::Lower(keyword);
      if (k == "points")
      {
        const std::size_t n = Count("POINTS");
        const std::vector<double> xyz = Values(3 * n, Token(), "POINTS");
        for (std::size_t i = 0; i < n; ++i)
        {
          result.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        }
      }
      else if (k == "lines" || k == "vertices" || k == "polygons" || k == "triangle_strips")
      {
        auto cells = Cells(keyword);
        if (k == "lines")
        {
          result.lines = std::move(cells);
        }
        else
        {
          result.otherCells += cells.size();
        }
      }
      else if (k == "point_data" || k == "cell_data")
      {
        pointData = k == "point_data";
        tuples = Count(keyword);
      }
      else if (k == "scalars")
      {
        const std::string name = Token();
        const std::string type = Token();
        std::size_t components = 1;
        const std::size_t mark = m_Position;
        const std::string next = Token();
        if (detail::Lower(next) == "lookup_table")
        {
          Token();
        }
        else if (long long c = 0; detail::ParseInteger(next, c) && c >= 1 && c <= 4)
        {
          components = static_cast<std::size_t>(c);
          const std::size_t again = m_Position;
          if (detail::Lower(Token()) == "lookup_table")
            Token();
          else
            m_Position = again;
        }
        else
        {
          m_Position = mark;
        }
        Keep(result, pointData, name, components, Values(tuples * components, type, "SCALARS " + name));
      }
      else if (k == "vectors" || k == "normals")
      {
        const std::string name = Token();
        Values(3 * tuples, Token(), keyword + " " + name);
      }
      else if (k == "field")
      {
        Token(); // the field's name
        const std::size_t arrays = Count("FIELD");
        for (std::size_t a = 0; a < arrays; ++a)
        {
          const std::string name = Token();
          if (detail::Lower(name) == "metadata")
          {
            SkipMetadata();
            --a;
            continue;
          }
          const std::size_t components = Count("FIELD " + name);
          const std::size_t count = Count("FIELD " + name);
          Keep(result, pointData, name, components, Values(components * count, Token(), "FIELD " + name));
        }
      }
      else if (k == "metadata")
      {
        SkipMetadata();
      }
      else if (k == "lookup_table")
      {
        Token();
        const std::size_t n = Count("LOOKUP_TABLE");
        Values(4 * n, m_Binary ? "unsigned_char" : "float", "LOOKUP_TABLE");
      }
      else
      {
        Fail(keyword, "a section this reader does not know (expected POINTS, LINES, POINT_DATA, SCALARS, FIELD, ...)");
      }
    }
    return result;
  }

private:
  [[noreturn]] void Fail(const std::string & field, const std::string & problem) const
  {
    throw InputError(m_File, field, problem);
  }

  std::string Line()
  {
    const std::size_t end = m_Text.find('\n', m_Position);
    std::string line = m_Text.substr(m_Position, end == std::string::npos ? std::string::npos : end - m_Position);
    m_Position = end == std::string::npos ? m_Text.size() : end + 1;
    if (!line.empty() && line.back() == '\r')
    {
      line.pop_back();
    }
    return line;
  }

  /** The next whitespace-separated token, or "" at the end. */
  std::string Token()
  {
    while (m_Position < m_Text.size() && std::isspace(static_cast<unsigned char>(m_Text[m_Position])))
    {
      ++m_Position;
    }
    const std::size_t start = m_Position;
    while (m_Position < m_Text.size() && !std::isspace(static_cast<unsigned char>(m_Text[m_Position])))
    {
      ++m_Position;
    }
    return m_Text.substr(start, m_Position - start);
  }

  std::size_t Count(const std::string & field)
  {
    const std::string token = Token();
    const std::optional<std::size_t> n = CountOf(token);
    if (!n)
    {
      Fail(field, "expected a count, got " + Shown(token));
    }
    return *n;
  }

  /** `count` values of `type`: ASCII tokens, or big-endian bytes starting after the keyword line. */
  std::vector<double> Values(std::size_t count, const std::string & typeName, const std::string & field)
  {
    const std::optional<VtkType> type = ParseVtkType(typeName);
    if (!type)
    {
      Fail(field, "unknown data type " + Shown(typeName));
    }
    const std::size_t size = type->size;
    std::vector<double> values;
    values.reserve(std::min<std::size_t>(count, 1u << 24));
    if (m_Binary)
    {
      // The block starts after the end of the line that announced it.
      const std::size_t newline = m_Text.find('\n', m_Position);
      m_Position = newline == std::string::npos ? m_Text.size() : newline + 1;
      if (count > (m_Text.size() - m_Position) / size)
      {
        Fail(field, "the file ends inside its " + std::to_string(count) + " binary values");
      }
      const auto * p = reinterpret_cast<const unsigned char *>(m_Text.data() + m_Position);
      for (std::size_t i = 0; i < count; ++i)
      {
        values.push_back(BinaryValue(p + i * size, *type, true));
      }
      m_Position += count * size;
    }
    else
    {
      for (std::size_t i = 0; i < count; ++i)
      {
        const std::string token = Token();
        double value = 0;
        if (!detail::ParseDouble(token, value))
        {
          Fail(field, "value " + std::to_string(i) + ": expected a number, got " + Shown(token));
        }
        values.push_back(value);
      }
    }
    RequireFinite(values, m_File, field);
    return values;
  }

  /** LINES n size + (count ids)... in the classic layout, or LINES offsets connectivity followed by
   * OFFSETS and CONNECTIVITY arrays (VTK 5.1). */
  std::vector<std::vector<std::int64_t>> Cells(const std::string & keyword)
  {
    const std::size_t a = Count(keyword);
    const std::size_t b = Count(keyword);
    const std::size_t mark = m_Position;
    if (detail::Lower(Token()) == "offsets")
    {
      const std::vector<double> offsets = Values(a, Token(), keyword + " OFFSETS");
      if (detail::Lower(Token()) != "connectivity")
      {
        Fail(keyword, "expected CONNECTIVITY after OFFSETS");
      }
      const std::vector<double> connectivity = Values(b, Token(), keyword + " CONNECTIVITY");
      return CellsFromOffsets(offsets, connectivity, true, m_File, keyword);
    }
    m_Position = mark;
    const std::vector<double> ids = Values(b, "int", keyword);
    std::vector<std::vector<std::int64_t>> cells;
    std::size_t k = 0;
    for (std::size_t c = 0; c < a; ++c)
    {
      if (k >= ids.size() || !(ids[k] >= 0) || ids[k] > static_cast<double>(ids.size() - k - 1))
      {
        Fail(keyword, "cell " + std::to_string(c) + " runs past the " + std::to_string(b) + " values given");
      }
      const auto n = static_cast<std::size_t>(ids[k++]);
      std::vector<std::int64_t> cell;
      for (std::size_t i = 0; i < n; ++i)
      {
        cell.push_back(IdOf(ids[k++]));
      }
      cells.push_back(std::move(cell));
    }
    return cells;
  }

  void SkipMetadata()
  {
    // METADATA blocks (VTK 8+) end at an empty line.
    Line();
    while (m_Position < m_Text.size() && !detail::Trim(Line()).empty())
    {
    }
  }

  static void Keep(Polylines & result,
                   bool pointData,
                   const std::string & name,
                   std::size_t components,
                   std::vector<double> values)
  {
    if (pointData && components == 1)
    {
      result.pointArrays[name] = std::move(values);
    }
  }

  std::string m_File;
  std::string m_Text;
  std::size_t m_Position = 0;
  bool m_Binary = false;
};

/** Standard base64, ignoring white space; false on any other character. */
bool
DecodeBase64(const std::string & text, std::size_t begin, std::size_t end, std::string & out)
{
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  unsigned buffer = 0;
  int bits = 0;
  for (std::size_t i = begin; i < end; ++i)
  {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c)))
      continue;
    if (c == '=')
    {
      buffer = 0;
      bits = 0;
      continue;
    }
    const auto value = alphabet.find(c);
    if (value == std::string::npos)
      return false;
    buffer = (buffer << 6) | static_cast<unsigned>(value);
    bits += 6;
    if (bits >= 8)
    {
      bits -= 8;
      out.push_back(static_cast<char>((buffer >> bits) & 0xff));
    }
  }
  return true;
}

/** The XML format's DataArray contents, in any of its encodings. */
class XmlPolydataReader
{
public:
  XmlPolydataReader(std::string file, const XmlElement & root, std::string appended, bool appendedBase64)
    : m_File(std::move(file))
    , m_Root(root)
    , m_Appended(std::move(appended))
    , m_AppendedBase64(appendedBase64)
  {
    if (root.name != "VTKFile")
    {
      Fail(root.name, "expected the root element <VTKFile>");
    }
    if (Attribute(root, "type") != "PolyData")
    {
      Fail("VTKFile.type", "expected PolyData (centrelines are polylines), got " + Shown(Attribute(root, "type")));
    }
    m_BigEndian = Attribute(root, "byte_order") == "BigEndian";
    const std::string header = Attribute(root, "header_type");
    m_HeaderSize = header == "UInt64" ? 8 : 4;
    const std::string compressor = Attribute(root, "compressor");
    if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    {
      Fail("VTKFile.compressor", "only vtkZLibDataCompressor is supported, got " + Shown(compressor));
    }
    m_Compressed = !compressor.empty();
  }

  Polylines Read()
  {
    const XmlElement * polydata = Child(m_Root, "PolyData");
    const XmlElement * piece = polydata ? Child(*polydata, "Piece") : nullptr;
    if (!piece)
    {
      Fail("VTKFile.PolyData.Piece", "missing");
    }
    const std::size_t pointCount = Count(*piece, "NumberOfPoints");
    Polylines result;
    if (const XmlElement * points = Child(*piece, "Points"))
    {
      const XmlElement * array = Child(*points, "DataArray");
      if (!array)
      {
        Fail("Points", "no DataArray");
      }
      const std::vector<double> xyz = Values(*array, "Points.DataArray", 3 * pointCount);
      for (std::size_t i = 0; i < pointCount; ++i)
      {
        result.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      }
    }
    for (const char * kind : { "Verts", "Lines", "Strips", "Polys" })
    {
      const XmlElement * cells = Child(*piece, kind);
      const std::size_t count = Count(*piece, std::string("NumberOf") + kind);
      if (!cells || count == 0)
      {
        continue;
      }
      const XmlElement * connectivity = Named(*cells, "connectivity");
      const XmlElement * offsets = Named(*cells, "offsets");
      if (!connectivity || !offsets)
      {
        Fail(kind, "expected DataArrays named connectivity and offsets");
      }
      const std::vector<double> o = Values(*offsets, std::string(kind) + ".offsets", count);
      if (!o.empty() && !(o.back() >= 0 && o.back() <= static_cast<double>(1u << 31)))
      {
        Fail(std::string(kind) + ".offsets", "the last offset " + NumberText(o.back()) + " is no cell count");
      }
      const std::size_t total = o.empty() ? 0 : static_cast<std::size_t>(o.back());
      const std::vector<double> c = Values(*connectivity, std::string(kind) + ".connectivity", total);
      auto list = CellsFromOffsets(o, c, false, m_File, kind);
      if (std::string(kind) == "Lines")
        result.lines = std::move(list);
      else
        result.otherCells += list.size();
    }
    if (const XmlElement * data = Child(*piece, "PointData"))
    {
      for (const XmlElement & array : data->children)
      {
        const std::string components = Attribute(array, "NumberOfComponents");
        if (array.name == "DataArray" && (components.empty() || components == "1"))
        {
          const std::string name = Attribute(array, "Name");
          result.pointArrays[name] = Values(array, "PointData." + name, pointCount);
        }
      }
    }
    return result;
  }

private:
  [[noreturn]] void Fail(const std::string & field, const std::string & problem) const
  {
    throw InputError(m_File, field, problem);
  }

  static std::string Attribute(const XmlElement & e, const std::string & name)
  {
    const auto it = e.attributes.find(name);
    return it == e.attributes.end() ? std::string() : it->second;
  }
  static const XmlElement * Child(const XmlElement & e, const std::string & name)
  {
    for (const XmlElement & c : e.children)
      if (c.name == name)
        return &c;
    return nullptr;
  }
  static const XmlElement * Named(const XmlElement & e, const std::string & name)
  {
    for (const XmlElement & c : e.children)
      if (c.name == "DataArray" && Attribute(c, "Name") == name)
        return &c;
    return nullptr;
  }

  std::size_t Count(const XmlElement & e, const std::string & attribute) const
  {
    const std::string text = Attribute(e, attribute);
    if (text.empty())
      return 0;
    const std::optional<std::size_t> n = CountOf(text);
    if (!n)
    {
      Fail("Piece." + attribute, "expected a count, got " + Shown(text));
    }
    return *n;
  }

  std::uint64_t Header(const std::string & bytes, std::size_t index, const std::string & field) const
  {
    if ((index + 1) * m_HeaderSize > bytes.size())
    {
      Fail(field, "the binary header is cut short");
    }
    // An integer, not BinaryValue's double: a 64-bit size may not fit one.
    return UnsignedBits(
      reinterpret_cast<const unsigned char *>(bytes.data()) + index * m_HeaderSize, m_HeaderSize, m_BigEndian);
  }

  /** The raw bytes of an array stored as a header and a payload (binary or appended data). For a
   * compressed array the header lists its blocks and the payload holds them deflated. `base64`:
   * header and payload are base64 text starting at `begin` of `text`. */
  std::string Payload(const std::string & text,
                      std::size_t begin,
                      std::size_t end,
                      bool base64,
                      std::size_t maximumBytes,
                      const std::string & field)
  {
    const auto decoded = [&](std::size_t from, std::size_t to)
    {
      std::string out;
      if (!DecodeBase64(text, from, to, out))
        Fail(field, "not valid base64");
      return out;
    };
    const auto chars = [](std::size_t bytes) { return 4 * ((bytes + 2) / 3); };
    if (!m_Compressed)
    {
      const std::string all = base64 ? decoded(begin, end) : text.substr(begin, end - begin);
      const std::uint64_t size = Header(all, 0, field);
      if (size > all.size() - m_HeaderSize)
        Fail(field, "the header announces " + std::to_string(size) + " bytes, more than the array holds");
      return all.substr(m_HeaderSize, static_cast<std::size_t>(size));
    }
    // Compressed: [blocks][block size][last block size][compressed size of each block], then blocks.
    std::string head = base64 ? decoded(begin, std::min(end, begin + chars(3 * m_HeaderSize)))
                              : text.substr(begin, std::min(end - begin, 3 * m_HeaderSize));
    const std::uint64_t blocks = Header(head, 0, field);
    if (blocks > (1u << 24))
      Fail(field, "the header announces " + std::to_string(blocks) + " blocks");
    const std::size_t headerBytes = static_cast<std::size_t>(3 + blocks) * m_HeaderSize;
    const std::size_t headerChars = base64 ? chars(headerBytes) : headerBytes;
    if (begin + headerChars > end)
      Fail(field, "the binary header is cut short");
    head = base64 ? decoded(begin, begin + headerChars) : text.substr(begin, headerBytes);
    const std::uint64_t blockSize = Header(head, 1, field);
    const std::uint64_t lastSize = Header(head, 2, field);
    const std::string body =
      base64 ? decoded(begin + headerChars, end) : text.substr(begin + headerBytes, end - begin - headerBytes);
    std::string out;
    std::size_t at = 0;
    for (std::uint64_t b = 0; b < blocks; ++b)
    {
      const std::uint64_t compressed = Header(head, static_cast<std::size_t>(3 + b), field);
      const std::uint64_t expected = (b + 1 == blocks && lastSize != 0) ? lastSize : blockSize;
      if (compressed > body.size() - at)
        Fail(field, "block " + std::to_string(b) + " runs past the data");
      // Never inflate more than the array can hold, nor more than deflate can give (1032:1): a
      // header may announce anything.
      if (expected > maximumBytes - out.size() || expected > 1032 * compressed + 64)
        Fail(field,
             "block " + std::to_string(b) + " announces " + std::to_string(expected) +
               " bytes, more than the array holds or its compressed size can give");
      std::string block(static_cast<std::size_t>(expected), '\0');
      uLongf length = static_cast<uLongf>(expected);
      if (uncompress(reinterpret_cast<Bytef *>(block.data()),
                     &length,
                     reinterpret_cast<const Bytef *>(body.data() + at),
                     static_cast<uLong>(compressed)) != Z_OK ||
          length != expected)
      {
        Fail(field, "block " + std::to_string(b) + " does not inflate to its announced size");
      }
      out += block;
      at += static_cast<std::size_t>(compressed);
    }
    return out;
  }

  std::vector<double> Values(const XmlElement & array, const std::string & field, std::size_t count)
  {
    const std::string typeName = Attribute(array, "type");
    const std::optional<VtkType> type = ParseVtkType(typeName);
    if (!type)
      Fail(field, "unknown data type " + Shown(typeName));
    const std::size_t size = type->size;
    const std::string format = Attribute(array, "format");
    std::vector<double> values;
    if (format == "ascii")
    {
      std::istringstream words(array.text);
      std::string word;
      while (words >> word && values.size() <= count)
      {
        double v = 0;
        if (!detail::ParseDouble(word, v))
          Fail(field, "expected a number, got " + Shown(word));
        values.push_back(v);
      }
    }
    else
    {
      std::string bytes;
      if (format == "binary")
      {
        bytes = Payload(array.text, 0, array.text.size(), true, count * size, field);
      }
      else if (format == "appended")
      {
        long long offset = -1;
        if (!detail::ParseInteger(Attribute(array, "offset"), offset) || offset < 0 ||
            static_cast<std::size_t>(offset) > m_Appended.size())
          Fail(field + ".offset",
               "expected an offset into the appended data, got " + Shown(Attribute(array, "offset")));
        bytes = Payload(
          m_Appended, static_cast<std::size_t>(offset), m_Appended.size(), m_AppendedBase64, count * size, field);
      }
      else
      {
        Fail(field + ".format", "expected ascii, binary or appended, got " + Shown(format));
      }
      for (std::size_t i = 0; i + size <= bytes.size() && values.size() <= count; i += size)
      {
        values.push_back(BinaryValue(reinterpret_cast<const unsigned char *>(bytes.data()) + i, *type, m_BigEndian));
      }
    }
    if (values.size() != count)
    {
      Fail(field,
           "expected " + std::to_string(count) + " values, got " +
             (values.size() > count ? "more" : std::to_string(values.size())));
    }
    RequireFinite(values, m_File, field);
    return values;
  }

  std::string m_File;
  const XmlElement & m_Root;
  std::string m_Appended;
  bool m_AppendedBase64 = true;
  bool m_BigEndian = false;
  bool m_Compressed = false;
  std::size_t m_HeaderSize = 4;
};

/** The scene of a polydata's lines: one object, one centreline cylinder per line, radius from the
 * named point array. */
Scene
ScenePolylines(const Polylines & data, const std::string & file, const VesselReadOptions & options)
{
  const std::vector<double> * radii = nullptr;
  std::string radiusName;
  if (!options.radiusArray.empty())
  {
    const auto it = data.pointArrays.find(options.radiusArray);
    radii = it == data.pointArrays.end() ? nullptr : &it->second;
    radiusName = options.radiusArray;
  }
  else
  {
    for (const char * name : DefaultRadiusArrays)
    {
      const auto it = data.pointArrays.find(name);
      if (it != data.pointArrays.end())
      {
        radii = &it->second;
        radiusName = name;
        break;
      }
    }
  }
  if (!radii)
  {
    std::string present;
    for (const auto & [name, values] : data.pointArrays)
      present += (present.empty() ? "" : ", ") + name;
    throw InputError(file,
                     "point data",
                     (options.radiusArray.empty()
                        ? std::string("no radius array (MaximumInscribedSphereRadius, Radius)")
                        : "no point array " + Shown(options.radiusArray)) +
                       "; the file has " + (present.empty() ? std::string("no one-component point arrays") : present) +
                       "; name one with --radius-array");
  }
  if (data.lines.empty())
  {
    throw InputError(file, "LINES", "no line cells: a centreline file holds polylines");
  }
  detail::RepeatedPoints repeated;
  SceneObject object;
  object.name = "vessels";
  object.mu = options.mu;
  for (std::size_t l = 0; l < data.lines.size(); ++l)
  {
    std::vector<Eigen::Vector3d> points;
    std::vector<double> r;
    for (std::size_t k = 0; k < data.lines[l].size(); ++k)
    {
      const std::int64_t id = data.lines[l][k];
      const std::string where = "line " + std::to_string(l) + ", point " + std::to_string(k);
      if (id < 0 || static_cast<std::size_t>(id) >= data.points.size())
      {
        throw InputError(file,
                         where,
                         "point id " + std::to_string(id) + " is not one of the " + std::to_string(data.points.size()) +
                           " points");
      }
      const double radius = (*radii)[static_cast<std::size_t>(id)];
      if (!(radius > 0))
      {
        throw InputError(file, where + ", " + radiusName, "expected a positive radius, got " + NumberText(radius));
      }
      const Eigen::Vector3d & p = data.points[static_cast<std::size_t>(id)];
      if (!points.empty() && repeated.Repeats(p, points.back(), where))
      {
        continue;
      }
      points.push_back(p);
      r.push_back(radius);
    }
    if (points.size() < 2)
    {
      throw InputError(file, "line " + std::to_string(l), "has fewer than two distinct points");
    }
    object.cylinders.push_back(
      detail::MakeCentrelineCylinder("line-" + std::to_string(l), std::move(points), std::move(r)));
  }
  repeated.Report(file, options);
  if (data.otherCells > 0)
  {
    Warn(options.warning,
         file + ": ignored " + std::to_string(data.otherCells) +
           " vertex, polygon or strip cells; only lines are centrelines");
  }
  Scene scene;
  scene.objects.push_back(std::move(object));
  return scene;
}

} // namespace

Scene
ParseVtk(const std::string & text, const std::string & file, const VesselReadOptions & options)
{
  return ScenePolylines(LegacyReader(file, text).Read(), file, options);
}

Scene
ReadVtkFile(const std::string & file, const VesselReadOptions & options)
{
  return ParseVtk(ReadFileText(file), file, options);
}

Scene
ReadVtpFile(const std::string & file, const VesselReadOptions & options)
{
  return ParseVtp(ReadFileText(file), file, options);
}

Scene
ParseVtp(std::string text, const std::string & file, const VesselReadOptions & options)
{
  // Appended data may be raw bytes, which no XML parser takes: it is cut out of the document (from
  // the '_' after <AppendedData ...> to </AppendedData>) and read on its own.
  std::string appended;
  bool appendedBase64 = true;
  const std::size_t tag = text.find("<AppendedData");
  if (tag != std::string::npos)
  {
    const std::size_t open = text.find('>', tag);
    const std::size_t underscore = open == std::string::npos ? std::string::npos : text.find('_', open);
    const std::size_t close = text.rfind("</AppendedData>");
    if (underscore == std::string::npos || close == std::string::npos || close < underscore)
    {
      throw InputError(file, "AppendedData", "expected '_' then the data then </AppendedData>");
    }
    appendedBase64 = text.substr(tag, open - tag).find("encoding=\"raw\"") == std::string::npos;
    // What follows the last array (VTK writes a new line) is never read: the headers give the sizes.
    appended = text.substr(underscore + 1, close - underscore - 1);
    text.erase(open + 1, close - open - 1);
  }
  const XmlElement root = ParseXmlText(text, file);
  return ScenePolylines(XmlPolydataReader(file, root, std::move(appended), appendedBase64).Read(), file, options);
}

} // namespace vdrr
