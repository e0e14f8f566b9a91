#include "vdrrGrayImage.h"

#include "vdrrInputError.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace vdrr
{

namespace
{
std::string
DepthName(int depth)
{
  switch (depth)
  {
    case CV_8U:
      return "8-bit unsigned";
    case CV_8S:
      return "8-bit signed";
    case CV_16U:
      return "16-bit unsigned";
    case CV_16S:
      return "16-bit signed";
    case CV_32S:
      return "32-bit integer";
    case CV_32F:
      return "32-bit float";
    case CV_64F:
      return "64-bit float";
    default:
      return "depth " + std::to_string(depth);
  }
}

bool
IsImageFileName(const std::filesystem::path & path)
{
  std::string extension = path.extension().string();
  std::transform(extension.begin(),
                 extension.end(),
                 extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg" || extension == ".tif" ||
         extension == ".tiff" || extension == ".pgm" || extension == ".bmp";
}
} // namespace

void
CheckGrayImage(const cv::Mat & image, const std::string & name)
{
  if (image.empty())
  {
    throw std::invalid_argument(name + ": the image is empty");
  }
  if (image.channels() != 1)
  {
    throw std::invalid_argument(name + ": expected a gray (one-channel) image, got " +
                                std::to_string(image.channels()) + " channels");
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U)
  {
    throw std::invalid_argument(name + ": expected an 8- or 16-bit unsigned image, got " + DepthName(image.depth()));
  }
}

cv::Mat
ReadGrayImage(const std::string & file)
{
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error))
  {
    throw InputError(file, "", "no such file");
  }
  cv::Mat image = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (image.empty())
  {
    throw InputError(file, "", "cannot read the image (not a format OpenCV reads, or damaged)");
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U)
  {
    throw InputError(file, "", "expected an 8- or 16-bit unsigned image, got " + DepthName(image.depth()));
  }
  if (image.channels() == 3)
  {
    cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  }
  else if (image.channels() == 4)
  {
    cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  }
  else if (image.channels() != 1)
  {
    throw InputError(
      file, "", "expected a gray or colour image, got " + std::to_string(image.channels()) + " channels");
  }
  return image;
}

std::vector<NamedImage>
ReadGrayImageDirectory(const std::string & directory)
{
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
  {
    throw InputError(directory, "", "no such directory");
  }
  std::vector<std::filesystem::path> files;
  for (const auto & entry : std::filesystem::directory_iterator(directory))
  {
    if (entry.is_regular_file() && IsImageFileName(entry.path()))
    {
      files.push_back(entry.path());
    }
  }
  if (files.empty())
  {
    throw InputError(directory, "", "no images (.png, .jpg, .jpeg, .tif, .tiff, .pgm, .bmp) in the directory");
  }
  std::sort(files.begin(), files.end());
  std::vector<NamedImage> images;
  for (const auto & file : files)
  {
    images.push_back({ file.filename().string(), ReadGrayImage(file.string()) });
  }
  return images;
}

cv::Mat
NormalizedGray(const cv::Mat & image)
{
  CheckGrayImage(image, "image");
  cv::Mat normalized;
  image.convertTo(normalized, CV_32F, image.depth() == CV_8U ? 1.0 / 255.0 : 1.0 / 65535.0);
  return normalized;
}

} // namespace vdrr
