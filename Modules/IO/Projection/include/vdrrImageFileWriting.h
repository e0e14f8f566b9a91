#ifndef vdrrImageFileWriting_h
#define vdrrImageFileWriting_h

#include "itkImage.h"

#include <string>

namespace vdrr
{

/** How hard the image writers compress (Documentation/Formats.md "Output images"). Writing, not
 * projecting, dominated a render of 8 × 1024² views while the stacks were deflated at zlib's
 * default level; a user chooses between disk space and time:
 *  - None: `.mha` stacks are written raw (the fastest; a 1024² float view is 4 MiB);
 *  - Fast: deflated at zlib level 1 (line-integral stacks, mostly zeros, shrink about 18×);
 *  - Best: deflated at level 9 (a few per cent smaller than Fast, several times slower).
 * PNG always deflates; at None and Fast it is written with one row filter (none, or Up) and zlib's
 * run-length strategy at level 1, at Best with libpng's adaptive filters at level 9. */
enum class ImageCompression
{
  None,
  Fast,
  Best
};

/** "none", "fast" or "best"; throws std::invalid_argument naming the accepted words otherwise. */
ImageCompression ImageCompressionFromName(const std::string & name);
const char * ImageCompressionName(ImageCompression compression);

/** Writes `image` to `file` through ITK's image IO for the file's extension at the given
 * compression. Throws itk::ExceptionObject when the file cannot be written. Instantiated for the
 * pixel types the applications write: 8- and 16-bit grey and float images of 2 dimensions, float
 * stacks of 3. */
template<typename TImage>
void WriteImage(const TImage * image, const std::string & file, ImageCompression compression = ImageCompression::Fast);

} // namespace vdrr

#endif
