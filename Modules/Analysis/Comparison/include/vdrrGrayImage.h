#ifndef vdrrGrayImage_h
#define vdrrGrayImage_h

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace vdrr
{

/** An image with the name it is reported under (usually its file name). */
struct NamedImage
{
  std::string name;
  cv::Mat image; ///< 8- or 16-bit, one channel
};

/** Read an image for comparison: cv::IMREAD_UNCHANGED, colour (BGR/BGRA) converted to gray.
 * Throws vdrr::InputError naming the file when it is missing, unreadable, or not 8/16-bit. */
cv::Mat ReadGrayImage(const std::string & file);

/** The images (.png, .jpg, .jpeg, .tif, .tiff, .pgm, .bmp) in a directory, sorted by name, each read
 * with ReadGrayImage. Throws vdrr::InputError when the directory is missing or holds none. */
std::vector<NamedImage> ReadGrayImageDirectory(const std::string & directory);

/** Throws std::invalid_argument unless `image` is one channel of 8 or 16 bits. */
void CheckGrayImage(const cv::Mat & image, const std::string & name);

/** The image as CV_32F in [0, 1]: divided by 255 or 65535 by its depth. */
cv::Mat NormalizedGray(const cv::Mat & image);

} // namespace vdrr

#endif
