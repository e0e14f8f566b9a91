// The image writers (vdrrImageFileWriting): what they write, ITK reads back, at every compression.
#include "vdrrImageFileWriting.h"

#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <stdexcept>

namespace
{
using vdrr::ImageCompression;

std::string
Path(const std::string & name)
{
  const auto dir = std::filesystem::temp_directory_path() / "vdrr-image-writing";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/** An image with the structure of a displayed angiogram: a flat background, a darker band, noise. */
template<typename TImage>
typename TImage::Pointer
MakeImage(const typename TImage::SizeType & size, double maximum)
{
  auto image = TImage::New();
  typename TImage::RegionType region;
  region.SetSize(size);
  image->SetRegions(region);
  typename TImage::SpacingType spacing;
  for (unsigned d = 0; d < TImage::ImageDimension; ++d)
  {
    spacing[d] = 0.3 + 0.1 * d;
  }
  image->SetSpacing(spacing);
  image->Allocate();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(0, 0.05 * maximum);
  auto * p = image->GetBufferPointer();
  const std::size_t n = region.GetNumberOfPixels();
  for (std::size_t i = 0; i < n; ++i)
  {
    const bool band = (i / size[0]) % 17 < 4;
    p[i] = static_cast<typename TImage::PixelType>((band ? 0.3 : 0.9) * maximum - noise(rng));
  }
  return image;
}

template<typename TImage>
void
ExpectReadBack(const TImage * written, const std::string & file)
{
  auto reader = itk::ImageFileReader<TImage>::New();
  reader->SetFileName(file);
  reader->Update();
  const TImage * read = reader->GetOutput();
  ASSERT_EQ(read->GetLargestPossibleRegion().GetSize(), written->GetLargestPossibleRegion().GetSize()) << file;
  for (unsigned d = 0; d < TImage::ImageDimension; ++d)
  {
    EXPECT_NEAR(read->GetSpacing()[d], written->GetSpacing()[d], 1e-12) << file;
  }
  itk::ImageRegionConstIterator<TImage> a(written, written->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<TImage> b(read, read->GetLargestPossibleRegion());
  std::size_t differing = 0;
  for (; !a.IsAtEnd(); ++a, ++b)
  {
    differing += a.Get() != b.Get() ? 1 : 0;
  }
  EXPECT_EQ(differing, 0u) << file;
}

TEST(ImageFileWriting, PngsReadBackThroughItkAtEveryCompression)
{
  using Grey8 = itk::Image<unsigned char, 2>;
  using Grey16 = itk::Image<unsigned short, 2>;
  const auto grey8 = MakeImage<Grey8>({ { 300, 211 } }, 255);
  const auto grey16 = MakeImage<Grey16>({ { 128, 96 } }, 65535);
  for (const ImageCompression c : { ImageCompression::None, ImageCompression::Fast, ImageCompression::Best })
  {
    const std::string name = vdrr::ImageCompressionName(c);
    vdrr::WriteImage(grey8.GetPointer(), Path("grey8-" + name + ".png"), c);
    ExpectReadBack(grey8.GetPointer(), Path("grey8-" + name + ".png"));
    vdrr::WriteImage(grey16.GetPointer(), Path("grey16-" + name + ".PNG"), c);
    ExpectReadBack(grey16.GetPointer(), Path("grey16-" + name + ".PNG"));
  }
  // Best (adaptive filters, level 9) is the smallest. Which of None and Fast is smaller depends on
  // the picture (Up wins on a smooth angiogram, loses on this noise), so that is not asked.
  const auto bytes = [](const std::string & name) { return std::filesystem::file_size(Path(name)); };
  EXPECT_LE(bytes("grey8-best.png"), bytes("grey8-fast.png"));
  EXPECT_LE(bytes("grey8-best.png"), bytes("grey8-none.png"));
}

TEST(ImageFileWriting, StacksReadBackAndCompressionShrinksThem)
{
  using Stack = itk::Image<float, 3>;
  auto stack = Stack::New();
  Stack::RegionType region;
  region.SetSize({ { 64, 48, 3 } });
  stack->SetRegions(region);
  stack->Allocate();
  stack->FillBuffer(0.0f);
  stack->GetBufferPointer()[1000] = 1.25f; // sparse, as a tree's line integrals are
  for (const ImageCompression c : { ImageCompression::None, ImageCompression::Fast, ImageCompression::Best })
  {
    const std::string file = Path(std::string("stack-") + vdrr::ImageCompressionName(c) + ".mha");
    vdrr::WriteImage(stack.GetPointer(), file, c);
    ExpectReadBack(stack.GetPointer(), file);
  }
  EXPECT_GT(std::filesystem::file_size(Path("stack-none.mha")), 64u * 48 * 3 * 4);
  EXPECT_LT(std::filesystem::file_size(Path("stack-fast.mha")), 64u * 48 * 3 * 4 / 10);
}

TEST(ImageFileWriting, NamesAndRefusals)
{
  EXPECT_EQ(vdrr::ImageCompressionFromName("fast"), ImageCompression::Fast);
  EXPECT_EQ(vdrr::ImageCompressionFromName("none"), ImageCompression::None);
  EXPECT_EQ(vdrr::ImageCompressionFromName("best"), ImageCompression::Best);
  EXPECT_THROW(vdrr::ImageCompressionFromName("zip"), std::invalid_argument);
  const auto image = MakeImage<itk::Image<unsigned char, 2>>({ { 8, 8 } }, 255);
  EXPECT_THROW(vdrr::WriteImage(image.GetPointer(), Path("image.unknown-format")), std::invalid_argument);
  EXPECT_ANY_THROW(vdrr::WriteImage(image.GetPointer(), "/nonexistent-directory/x.png"));
}

} // namespace
