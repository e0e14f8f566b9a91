#include "vdrrPolychromaticTransmissionImageFilter.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{

using vdrr::Material;
using StackType = itk::Image<float, 3>;
using FilterType = vdrr::PolychromaticTransmissionImageFilter<StackType>;

/** A columns × rows × views stack whose pixels vary smoothly with a per-material scale. */
StackType::Pointer
MassThickness(double scale, unsigned columns = 37, unsigned rows = 23, unsigned views = 3)
{
  auto image = StackType::New();
  StackType::SizeType size = { { columns, rows, views } };
  image->SetRegions(StackType::RegionType(size));
  image->Allocate();
  float * p = image->GetBufferPointer();
  for (std::size_t i = 0; i < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++i)
  {
    p[i] = static_cast<float>(scale * (1 + std::sin(0.37 * static_cast<double>(i))));
  }
  return image;
}

TEST(PolychromaticTransmissionImageFilter, EqualsTheModelBitForBitOnAnyNumberOfThreads)
{
  const vdrr::Spectrum spectrum = vdrr::Spectrum::Tungsten(80, 3.5, 0.2);
  // Four materials: any number can be combined, one input each.
  const std::vector<Material> materials {
    Material::Iodine, Material::SoftTissue, Material::CorticalBone, Material::Aluminium
  };
  std::vector<StackType::Pointer> inputs;
  std::vector<const float *> planes;
  for (std::size_t m = 0; m < materials.size(); ++m)
  {
    inputs.push_back(MassThickness(m == 0 ? 0.01 : 2.0 / static_cast<double>(m)));
    planes.push_back(inputs.back()->GetBufferPointer());
  }
  const std::size_t n = inputs[0]->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<float> expected(n);
  vdrr::PolychromaticModel(spectrum, materials, vdrr::DetectorResponse::PhotonCounting)
    .Transmission(planes.data(), n, expected.data());
  for (unsigned workUnits : { 1u, 3u, 7u })
  {
    auto filter = FilterType::New();
    filter->SetSpectrum(spectrum);
    filter->SetDetectorResponse(vdrr::DetectorResponse::PhotonCounting);
    for (unsigned m = 0; m < materials.size(); ++m)
    {
      filter->SetMaterialInput(m, inputs[m], materials[m]);
    }
    filter->SetNumberOfWorkUnits(workUnits);
    filter->Update();
    ASSERT_EQ(filter->GetNumberOfMaterials(), materials.size());
    EXPECT_EQ(filter->GetMaterial(3), "aluminium");
    const float * t = filter->GetOutput()->GetBufferPointer();
    for (std::size_t i = 0; i < n; ++i)
    {
      ASSERT_EQ(t[i], expected[i]) << i << " on " << workUnits << " work units";
    }
  }
}

TEST(PolychromaticTransmissionImageFilter, MonochromaticIsBeerLambert)
{
  auto water = MassThickness(5.0, 8, 8, 1);
  auto filter = FilterType::New();
  filter->SetSpectrum(vdrr::Spectrum::Monochromatic(60));
  filter->SetMaterialInput(0, water, Material::Water);
  filter->Update();
  const double mu = vdrr::MassAttenuation(Material::Water, 60);
  for (std::size_t i = 0; i < 64; ++i)
  {
    const double expected = std::exp(-mu * water->GetBufferPointer()[i]);
    EXPECT_NEAR(filter->GetOutput()->GetBufferPointer()[i], expected, 1e-6 * expected) << i;
  }
}

TEST(PolychromaticTransmissionImageFilter, RefusesAMissingSpectrumOrMaterialOrAMismatchedSize)
{
  {
    auto filter = FilterType::New();
    filter->SetMaterialInput(0, MassThickness(1), Material::Water);
    EXPECT_THROW(filter->Update(), vdrr::InputError);
  }
  {
    auto filter = FilterType::New();
    filter->SetSpectrum(vdrr::Spectrum::Monochromatic(60));
    filter->SetMaterialInput(0, MassThickness(1), Material::Water);
    filter->SetMaterialInput(2, MassThickness(1), Material::Iodine);
    EXPECT_ANY_THROW(filter->Update());
  }
  {
    auto filter = FilterType::New();
    filter->SetSpectrum(vdrr::Spectrum::Monochromatic(60));
    filter->SetMaterialInput(0, MassThickness(1), Material::Water);
    filter->SetMaterialInput(1, MassThickness(1, 37, 23, 2), Material::Iodine);
    EXPECT_ANY_THROW(filter->Update());
  }
}

} // namespace
