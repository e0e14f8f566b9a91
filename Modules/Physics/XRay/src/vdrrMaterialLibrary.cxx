#include "vdrrMaterialLibrary.h"

#include "vdrrInputError.h"
#include "vdrrMaterialName.h"

#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

namespace vdrr
{

namespace
{

/** A table's own copy of its numbers; map nodes never move, so the pointers handed out stay valid. */
struct StoredTable
{
  std::vector<double> energiesKeV;
  std::vector<double> massAttenuation;

  static StoredTable Copy(const AttenuationTable & table)
  {
    return StoredTable { { table.energiesKeV, table.energiesKeV + table.size },
                         { table.massAttenuation, table.massAttenuation + table.size } };
  }

  AttenuationTable View() const
  {
    return AttenuationTable { energiesKeV.data(), massAttenuation.data(), energiesKeV.size() };
  }
};

std::mutex libraryMutex;

/** The library, with the built-ins entered on first use (a static library's linker would drop a
 * file that registered them by static objects). Callers hold libraryMutex. */
std::map<std::string, StoredTable> &
Library()
{
  static std::map<std::string, StoredTable> library = []
  {
    std::map<std::string, StoredTable> builtIns;
    for (const Material material : AllMaterials)
    {
      builtIns[ToString(material)] = StoredTable::Copy(NistTable(material));
    }
    return builtIns;
  }();
  return library;
}

std::string
KnownNames(const std::map<std::string, StoredTable> & library)
{
  std::string known;
  for (const auto & entry : library)
  {
    known += ' ' + entry.first;
  }
  return known;
}

/** Throws unless `table` is one LogLogInterpolate can read (see Register). */
void
CheckTable(const std::string & name, const AttenuationTable & table)
{
  const auto fail = [&](const std::string & problem)
  { throw InputError("", "material", "the table of material '" + name + "' " + problem); };
  if (table.size < 2 || table.energiesKeV == nullptr || table.massAttenuation == nullptr)
  {
    fail("needs at least two entries, got " + std::to_string(table.size));
  }
  for (std::size_t i = 0; i < table.size; ++i)
  {
    const double e = table.energiesKeV[i];
    const double value = table.massAttenuation[i];
    std::ostringstream entry;
    entry << "entry " << i << " (" << e << " keV, " << value << " cm^2/g)";
    if (!(e > 0) || !std::isfinite(e))
    {
      fail("has a photon energy that is not a positive number at " + entry.str());
    }
    if (!(value > 0) || !std::isfinite(value))
    {
      fail("has a mass attenuation that is not a positive number at " + entry.str());
    }
    if (i > 0 && e < table.energiesKeV[i - 1])
    {
      fail("has its energies out of ascending order at " + entry.str());
    }
    if (i > 1 && e == table.energiesKeV[i - 2])
    {
      fail("has one energy more than twice (an edge is two entries) at " + entry.str());
    }
  }
}

} // namespace

void
MaterialLibrary::Register(const std::string & name, const AttenuationTable & table)
{
  if (!IsMaterialName(name))
  {
    throw InputError(
      "", "material", "expected a material name, " + std::string(MaterialNameRule) + ", got '" + name + "'");
  }
  CheckTable(name, table);
  StoredTable stored = StoredTable::Copy(table);
  const std::lock_guard<std::mutex> lock(libraryMutex);
  auto & library = Library();
  const auto found = library.find(name);
  if (found == library.end())
  {
    library.emplace(name, std::move(stored));
  }
  else if (found->second.energiesKeV != stored.energiesKeV || found->second.massAttenuation != stored.massAttenuation)
  {
    throw InputError("", "material", "the material '" + name + "' is already registered with another table");
  }
}

bool
MaterialLibrary::Contains(const std::string & name)
{
  const std::lock_guard<std::mutex> lock(libraryMutex);
  return Library().count(name) != 0;
}

AttenuationTable
MaterialLibrary::Table(const std::string & name)
{
  const std::lock_guard<std::mutex> lock(libraryMutex);
  const auto & library = Library();
  const auto found = library.find(name);
  if (found == library.end())
  {
    throw InputError("", "material", "unknown material '" + name + "'; expected one of" + KnownNames(library));
  }
  return found->second.View();
}

double
MaterialLibrary::MassAttenuation(const std::string & name, double energyKeV)
{
  const AttenuationTable table = Table(name);
  const double lowest = table.energiesKeV[0];
  const double highest = table.energiesKeV[table.size - 1];
  if (!(energyKeV >= lowest && energyKeV <= highest))
  {
    std::ostringstream problem;
    problem << "expected a photon energy in [" << lowest << ", " << highest << "] keV (the range of the table of '"
            << name << "'), got " << energyKeV;
    throw InputError("", "energy_keV", problem.str());
  }
  return LogLogInterpolate(table.energiesKeV, table.massAttenuation, table.size, energyKeV);
}

std::vector<std::string>
MaterialLibrary::Names()
{
  const std::lock_guard<std::mutex> lock(libraryMutex);
  std::vector<std::string> names;
  for (const auto & entry : Library())
  {
    names.push_back(entry.first);
  }
  return names;
}

} // namespace vdrr
