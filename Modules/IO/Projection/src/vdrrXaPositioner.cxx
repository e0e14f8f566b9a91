#include "vdrrXaPositioner.h"

#include "vdrrInputError.h"
#include "vdrrJsonObjectReader.h"
#include "vdrrNumberText.h"

#include "itkGDCMImageIO.h"
#include "itkMetaDataObject.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vdrr
{

namespace
{
/** The seven attributes, with their DICOM keywords and tags, in the order they are checked. */
constexpr const char * primaryKey = "PositionerPrimaryAngle";
constexpr const char * secondaryKey = "PositionerSecondaryAngle";
constexpr const char * sidKey = "DistanceSourceToDetector";
constexpr const char * sodKey = "DistanceSourceToPatient";
constexpr const char * spacingKey = "ImagerPixelSpacing";
constexpr const char * rowsKey = "Rows";
constexpr const char * columnsKey = "Columns";
} // namespace

ProjectionView
ViewFromXaPositioner(const std::string & name, const XaPositioner & xa, const std::string & file)
{
  const auto require = [&](bool ok, const char * key, const std::string & problem)
  {
    if (!ok)
    {
      throw InputError(file, key, problem);
    }
  };
  require(std::isfinite(xa.primaryDeg),
          primaryKey,
          "expected a finite angle in degrees, got " + ExactNumberText(xa.primaryDeg));
  require(std::isfinite(xa.secondaryDeg),
          secondaryKey,
          "expected a finite angle in degrees, got " + ExactNumberText(xa.secondaryDeg));
  require(xa.sourceToPatient > 0 && std::isfinite(xa.sourceToPatient),
          sodKey,
          "expected a positive distance in mm, got " + ExactNumberText(xa.sourceToPatient));
  require(xa.sourceToDetector > xa.sourceToPatient && std::isfinite(xa.sourceToDetector),
          sidKey,
          "expected a distance beyond DistanceSourceToPatient (" + ExactNumberText(xa.sourceToPatient) + " mm), got " +
            ExactNumberText(xa.sourceToDetector));
  for (double s : xa.imagerPixelSpacing)
  {
    require(s > 0 && std::isfinite(s),
            spacingKey,
            "expected two positive spacings in mm, got " + ExactNumberText(xa.imagerPixelSpacing[0]) + "\\" +
              ExactNumberText(xa.imagerPixelSpacing[1]));
  }
  require(xa.rows > 0 && xa.rows <= 100000, rowsKey, "expected 1 to 100000 rows, got " + std::to_string(xa.rows));
  require(xa.columns > 0 && xa.columns <= 100000,
          columnsKey,
          "expected 1 to 100000 columns, got " + std::to_string(xa.columns));
  CArmAngles angles;
  angles.primaryDeg = xa.primaryDeg;
  angles.secondaryDeg = xa.secondaryDeg;
  angles.sid = xa.sourceToDetector;
  angles.sod = xa.sourceToPatient;
  DetectorSpec detector;
  detector.size = { xa.columns, xa.rows };
  // DICOM gives the spacing between rows first: that is along v.
  detector.spacing = Eigen::Vector2d(xa.imagerPixelSpacing[1], xa.imagerPixelSpacing[0]);
  return ProjectionView::FromCArm(name, angles, detector);
}

XaPositioner
ParseXaPositionerJson(const nlohmann::json & value, const std::string & file, const std::string & path)
{
  JsonObjectReader r(value, file, path);
  for (const char * key : { primaryKey, secondaryKey, sidKey, sodKey, spacingKey, rowsKey, columnsKey })
  {
    if (!r.Has(key))
    {
      throw InputError(file, JsonMember(path, key), "missing (all seven XA positioner attributes are required)");
    }
  }
  XaPositioner xa;
  const ValueRange finite = ValueRange::Finite();
  r.Number(primaryKey, xa.primaryDeg, finite, "a finite angle in degrees");
  r.Number(secondaryKey, xa.secondaryDeg, finite, "a finite angle in degrees");
  r.Number(sidKey, xa.sourceToDetector, ValueRange::Above(0), "a positive distance in mm");
  r.Number(sodKey, xa.sourceToPatient, ValueRange::Above(0), "a positive distance in mm");
  r.Two(spacingKey, xa.imagerPixelSpacing, ValueRange::Above(0), "two positive spacings in mm (rows, columns)");
  r.Count(rowsKey, xa.rows, ValueRange::Closed(1, 100000).Integers(), "1 to 100000 rows");
  r.Count(columnsKey, xa.columns, ValueRange::Closed(1, 100000).Integers(), "1 to 100000 columns");
  r.Finish();
  return xa;
}

XaPositioner
ReadXaPositionerDicom(const std::string & file, const WarningSink & warn)
{
  auto io = itk::GDCMImageIO::New();
  if (!io->CanReadFile(file.c_str()))
  {
    throw InputError(file, "", "not a DICOM file that GDCM can read");
  }
  io->SetFileName(file);
  try
  {
    io->ReadImageInformation();
  }
  catch (const itk::ExceptionObject & e)
  {
    throw InputError(file, "", std::string("DICOM header: ") + e.GetDescription());
  }
  const itk::MetaDataDictionary & dictionary = io->GetMetaDataDictionary();
  // GDCM hands every attribute over as text, tag "gggg|eeee"; multi-valued ones are '\'-separated.
  const auto text = [&](const char * tag, const char * key)
  {
    std::string value;
    if (!itk::ExposeMetaData<std::string>(dictionary, tag, value))
    {
      throw InputError(file, key, std::string("missing (tag ") + tag + "): not an XA image with positioner attributes");
    }
    return value;
  };
  const auto numbers = [&](const char * tag, const char * key, std::size_t count)
  {
    std::string value = text(tag, key);
    for (char & c : value)
    {
      if (c == '\\')
        c = ' ';
    }
    std::istringstream in(value);
    std::vector<double> out;
    double x;
    while (in >> x)
    {
      out.push_back(x);
    }
    if (out.size() != count || !in.eof())
    {
      throw InputError(file, key, "expected " + std::to_string(count) + " number(s), got \"" + text(tag, key) + "\"");
    }
    return out;
  };
  XaPositioner xa;
  xa.primaryDeg = numbers("0018|1510", primaryKey, 1)[0];
  xa.secondaryDeg = numbers("0018|1511", secondaryKey, 1)[0];
  xa.sourceToDetector = numbers("0018|1110", sidKey, 1)[0];
  xa.sourceToPatient = numbers("0018|1111", sodKey, 1)[0];
  const std::vector<double> spacing = numbers("0018|1164", spacingKey, 2);
  xa.imagerPixelSpacing = { spacing[0], spacing[1] };
  xa.rows = static_cast<unsigned>(io->GetDimensions(1));
  xa.columns = static_cast<unsigned>(io->GetDimensions(0));

  // Motion during a run: the largest per-frame increment (relative to the first frame) of the
  // attributes a DYNAMIC motion brings, where present and numeric.
  const auto optional = [&](const char * tag)
  {
    std::string value;
    itk::ExposeMetaData<std::string>(dictionary, tag, value);
    return value;
  };
  const auto largest = [&](const char * tag)
  {
    std::string value = optional(tag);
    std::replace(value.begin(), value.end(), '\\', ' ');
    std::istringstream in(value);
    double x = 0;
    double most = 0;
    while (in >> x)
    {
      most = std::max(most, std::abs(x));
    }
    return most;
  };
  const auto dynamic = [&](const char * tag) { return optional(tag).find("DYNAMIC") != std::string::npos; };
  if (dynamic("0018|1134"))
  {
    const double table = std::max({ largest("0018|1135"), largest("0018|1136"), largest("0018|1137") });
    if (table > 0)
    {
      std::ostringstream line;
      line << file << ": the table moves during the run (Table Motion DYNAMIC, increments up to " << table
           << " mm); the view is the first frame's";
      Warn(warn, line.str());
    }
  }
  if (dynamic("0018|1500"))
  {
    const double turn = std::max(largest("0018|1520"), largest("0018|1521"));
    if (turn > 0)
    {
      std::ostringstream line;
      line << file << ": the C-arm turns during the run (Positioner Motion DYNAMIC, increments up to " << turn
           << " degrees); the view is the first frame's";
      Warn(warn, line.str());
    }
  }
  return xa;
}

} // namespace vdrr
