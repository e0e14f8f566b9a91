// The material library: the NIST built-ins by name, to the last bit of MassAttenuation(Material),
// registered tables, and the refusals (bad names, bad tables, a name given two tables).

#include "vdrrMaterialLibrary.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace
{

TEST(MaterialLibrary, BuiltInsAreTheNistMaterialsByTheirNames)
{
  const std::vector<std::string> names = vdrr::MaterialLibrary::Names();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const vdrr::Material material : vdrr::AllMaterials)
  {
    const std::string name = vdrr::ToString(material);
    SCOPED_TRACE(name);
    ASSERT_TRUE(vdrr::MaterialLibrary::Contains(name));
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end());
    const vdrr::AttenuationTable table = vdrr::MaterialLibrary::Table(name);
    const vdrr::AttenuationTable nist = vdrr::NistTable(material);
    ASSERT_EQ(table.size, nist.size);
    for (std::size_t i = 0; i < table.size; ++i)
    {
      EXPECT_EQ(table.energiesKeV[i], nist.energiesKeV[i]);
      EXPECT_EQ(table.massAttenuation[i], nist.massAttenuation[i]);
    }
    // Grid points, the iodine edge and points between: the same number as by the enum.
    for (double e : { 10.0, 12.5, 33.0, vdrr::IodineKEdgeKeV, 33.2, 60.0, 81.7, 150.0 })
    {
      EXPECT_EQ(vdrr::MaterialLibrary::MassAttenuation(name, e), vdrr::MassAttenuation(material, e)) << e;
    }
  }
}

TEST(MaterialLibrary, UnknownNamesAndEnergiesOutsideTheTableAreRefused)
{
  EXPECT_FALSE(vdrr::MaterialLibrary::Contains("unobtainium"));
  try
  {
    vdrr::MaterialLibrary::Table("unobtainium");
    FAIL() << "no exception";
  }
  catch (const vdrr::InputError & e)
  {
    EXPECT_EQ(e.Field(), "material");
    EXPECT_NE(std::string(e.what()).find("unknown material 'unobtainium'; expected one of "), std::string::npos)
      << e.what();
    EXPECT_NE(std::string(e.what()).find(" soft_tissue"), std::string::npos) << e.what();
  }
  for (double e : { 9.99, 150.01, std::nan("") })
  {
    EXPECT_THROW(vdrr::MaterialLibrary::MassAttenuation("water", e), vdrr::InputError) << e;
  }
}

TEST(MaterialLibrary, RegisteredTablesAreCopiedAndInterpolatedLogLog)
{
  // A power law μ/ρ = 2·(E/20)^−3 from 20 to 80 keV, with a made-up edge at 50 keV.
  std::vector<double> energies { 20, 40, 50, 50, 80 };
  std::vector<double> values { 2, 0.25, 0.128, 0.5, 0.122 };
  vdrr::MaterialLibrary::Register("library_test_power_law",
                                  vdrr::AttenuationTable { energies.data(), values.data(), energies.size() });
  // Registering the very same table again is harmless; the copy outlives the caller's arrays.
  vdrr::MaterialLibrary::Register("library_test_power_law",
                                  vdrr::AttenuationTable { energies.data(), values.data(), energies.size() });
  energies.assign(5, 0.0);
  values.assign(5, 0.0);
  EXPECT_TRUE(vdrr::MaterialLibrary::Contains("library_test_power_law"));
  EXPECT_NEAR(vdrr::MaterialLibrary::MassAttenuation("library_test_power_law", 30), 2 * std::pow(1.5, -3), 1e-12);
  EXPECT_EQ(vdrr::MaterialLibrary::MassAttenuation("library_test_power_law", 50), 0.5); // above the edge
  EXPECT_THROW(vdrr::MaterialLibrary::MassAttenuation("library_test_power_law", 15), vdrr::InputError);
  EXPECT_THROW(vdrr::MaterialLibrary::MassAttenuation("library_test_power_law", 100), vdrr::InputError);
}

TEST(MaterialLibrary, BadNamesBadTablesAndSecondTablesAreRefused)
{
  const double energies[] = { 20, 80 };
  const double values[] = { 1, 0.1 };
  const vdrr::AttenuationTable good { energies, values, 2 };
  for (const char * bad : { "", "Lead", "lead glass", "pb-glass" })
  {
    EXPECT_THROW(vdrr::MaterialLibrary::Register(bad, good), vdrr::InputError) << bad;
    EXPECT_FALSE(vdrr::MaterialLibrary::Contains(bad)) << bad;
  }
  const double descending[] = { 80, 20 };
  const double thrice[] = { 20, 20, 20 };
  const double zero[] = { 1, 0 };
  const double three[] = { 1, 0.5, 0.1 };
  for (const vdrr::AttenuationTable & bad : { vdrr::AttenuationTable { energies, values, 1 },
                                              vdrr::AttenuationTable { descending, values, 2 },
                                              vdrr::AttenuationTable { thrice, three, 3 },
                                              vdrr::AttenuationTable { energies, zero, 2 } })
  {
    EXPECT_THROW(vdrr::MaterialLibrary::Register("library_test_bad_table", bad), vdrr::InputError);
  }
  EXPECT_FALSE(vdrr::MaterialLibrary::Contains("library_test_bad_table"));
  // A name keeps its table: neither a built-in nor a registered one can be given another.
  EXPECT_THROW(vdrr::MaterialLibrary::Register("water", good), vdrr::InputError);
  EXPECT_NO_THROW(vdrr::MaterialLibrary::Register("library_test_kept", good));
  const double other[] = { 1, 0.2 };
  EXPECT_THROW(vdrr::MaterialLibrary::Register("library_test_kept", vdrr::AttenuationTable { energies, other, 2 }),
               vdrr::InputError);
  EXPECT_EQ(vdrr::MaterialLibrary::MassAttenuation("library_test_kept", 80), 0.1);
}

} // namespace
