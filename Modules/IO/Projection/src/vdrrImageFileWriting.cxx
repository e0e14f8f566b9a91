#include "vdrrImageFileWriting.h"

#include "itkImageFileWriter.h"
#include "itkImageIOFactory.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace vdrr
{

namespace
{

/** What a PNG needs from an ITK image: rows of 8- or 16-bit grey samples. */
struct PngRaster
{
  const unsigned char * pixels = nullptr;
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int bitDepth = 8;
  const char * spacingU = nullptr; // ITK's sCAL chunk, so that ITK reads the spacing back
  const char * spacingV = nullptr;
};

/** libpng reports errors by longjmp; this frame holds only trivially destructible objects, so the
 * jump skips no destructor. Returns false (with libpng's message in `message`) on failure. */
bool
EncodePng(std::FILE * file, const PngRaster & raster, ImageCompression compression, char (&message)[256])
{
  message[0] = '\0';
  png_structp png = png_create_write_struct(
    PNG_LIBPNG_VER_STRING,
    message,
    [](png_structp p, png_const_charp text)
    {
      std::snprintf(static_cast<char *>(png_get_error_ptr(p)), 256, "%s", text);
      png_longjmp(p, 1);
    },
    [](png_structp, png_const_charp) {});
  if (png == nullptr)
  {
    std::snprintf(message, sizeof message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png)))
  {
    png_destroy_write_struct(&png, info == nullptr ? nullptr : &info);
    return false;
  }
  png_init_io(png, file);
  if (compression == ImageCompression::Best)
  {
    png_set_compression_level(png, Z_BEST_COMPRESSION); // libpng's adaptive choice of filter per row
  }
  else
  {
    // One filter and zlib's run-length strategy at its fastest level. Up suits a displayed
    // angiogram, whose rows change little from one to the next: on a 1024² view it is 2.7× faster
    // than libpng's adaptive filtering (ITK's PNGImageIO) and the file is smaller. None skips the
    // filter: a third faster again, for a third more bytes.
    png_set_filter(png, PNG_FILTER_TYPE_BASE, compression == ImageCompression::None ? PNG_FILTER_NONE : PNG_FILTER_UP);
    png_set_compression_level(png, Z_BEST_SPEED);
    png_set_compression_strategy(png, Z_RLE);
  }
  png_set_IHDR(png,
               info,
               raster.width,
               raster.height,
               raster.bitDepth,
               PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_set_sCAL_s(png, info, PNG_SCALE_METER, raster.spacingU, raster.spacingV);
  png_write_info(png, info);
  if (raster.bitDepth == 16)
  {
    png_set_swap(png); // PNG stores 16-bit samples big-endian
  }
  const std::size_t rowBytes = static_cast<std::size_t>(raster.width) * (raster.bitDepth / 8);
  for (png_uint_32 row = 0; row < raster.height; ++row)
  {
    png_write_row(png, raster.pixels + row * rowBytes);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

/** ITK's PNGImageIO writes the spacing as text in an sCAL chunk (labelled metres, holding
 * millimetres) and reads it back the same way; this writer keeps that convention. */
std::string
SpacingText(double spacing)
{
  std::ostringstream s;
  s.precision(17);
  s << spacing;
  return s.str();
}

template<typename TPixel>
void
WritePng(const itk::Image<TPixel, 2> * image, const std::string & file, ImageCompression compression)
{
  static_assert(std::is_same_v<TPixel, unsigned char> || std::is_same_v<TPixel, unsigned short>);
  const auto size = image->GetBufferedRegion().GetSize();
  if (image->GetBufferedRegion() != image->GetLargestPossibleRegion())
  {
    throw std::invalid_argument(file + ": only a whole image can be written as PNG");
  }
  const std::string spacingU = SpacingText(image->GetSpacing()[0]);
  const std::string spacingV = SpacingText(image->GetSpacing()[1]);
  PngRaster raster;
  raster.pixels = reinterpret_cast<const unsigned char *>(image->GetBufferPointer());
  raster.width = static_cast<png_uint_32>(size[0]);
  raster.height = static_cast<png_uint_32>(size[1]);
  raster.bitDepth = 8 * static_cast<int>(sizeof(TPixel));
  raster.spacingU = spacingU.c_str();
  raster.spacingV = spacingV.c_str();
  std::FILE * out = std::fopen(file.c_str(), "wb");
  if (out == nullptr)
  {
    throw std::runtime_error(file + ": cannot open for writing: " + std::strerror(errno));
  }
  char message[256];
  const bool encoded = EncodePng(out, raster, compression, message);
  const bool closed = std::fclose(out) == 0;
  if (!encoded || !closed)
  {
    throw std::runtime_error(file + ": write failed: " + (encoded ? std::string(std::strerror(errno)) : message));
  }
}

bool
HasPngExtension(const std::string & file)
{
  if (file.size() < 4)
  {
    return false;
  }
  std::string extension = file.substr(file.size() - 4);
  std::transform(
    extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  return extension == ".png";
}

} // namespace

ImageCompression
ImageCompressionFromName(const std::string & name)
{
  if (name == "none")
  {
    return ImageCompression::None;
  }
  if (name == "fast")
  {
    return ImageCompression::Fast;
  }
  if (name == "best")
  {
    return ImageCompression::Best;
  }
  throw std::invalid_argument("expected none, fast or best, got \"" + name + "\"");
}

const char *
ImageCompressionName(ImageCompression compression)
{
  switch (compression)
  {
    case ImageCompression::None:
      return "none";
    case ImageCompression::Fast:
      return "fast";
    case ImageCompression::Best:
      return "best";
  }
  return "none";
}

template<typename TImage>
void
WriteImage(const TImage * image, const std::string & file, ImageCompression compression)
{
  using Pixel = typename TImage::PixelType;
  if constexpr (TImage::ImageDimension == 2 &&
                (std::is_same_v<Pixel, unsigned char> || std::is_same_v<Pixel, unsigned short>))
  {
    if (HasPngExtension(file))
    {
      WritePng(image, file, compression);
      return;
    }
  }
  itk::ImageIOBase::Pointer io =
    itk::ImageIOFactory::CreateImageIO(file.c_str(), itk::ImageIOFactory::IOFileModeEnum::WriteMode);
  if (!io)
  {
    throw std::invalid_argument(file + ": no image format for this file name's extension");
  }
  // PNG has no uncompressed form in ITK (its level is clamped to 1 or more), so None writes it as Fast.
  const bool deflate = compression != ImageCompression::None || HasPngExtension(file);
  io->SetUseCompression(deflate);
  io->SetCompressionLevel(compression == ImageCompression::Best ? 9 : 1);
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(file);
  writer->SetImageIO(io);
  writer->SetUseCompression(deflate);
  writer->Update();
}

template void WriteImage(const itk::Image<unsigned char, 2> *, const std::string &, ImageCompression);
template void WriteImage(const itk::Image<unsigned short, 2> *, const std::string &, ImageCompression);
template void WriteImage(const itk::Image<float, 2> *, const std::string &, ImageCompression);
template void WriteImage(const itk::Image<float, 3> *, const std::string &, ImageCompression);

} // namespace vdrr
