#ifndef vdrrBackgroundSpectrum_h
#define vdrrBackgroundSpectrum_h

#include <opencv2/core.hpp>

namespace vdrr
{

/** The anatomy behind the vessels, as two numbers: how its power falls with spatial frequency and
 * how much it varies over the field. Real frames and ours differed most in exactly these (a
 * spectrum slope of about −3.3 against −3.0, a large-scale variation of 0.22 against 0.29). */
struct BackgroundSpectrum
{
  /** Slope of log power against log frequency of the background's radially averaged power
   * spectrum, fitted over 4 to 64 cycles per image width (Hann-windowed central square). */
  double slope = 0;
  /** Coefficient of variation (std/mean) of the background averaged down to 16 × 16 blocks. */
  double largeScaleVariation = 0;
};

/** The background of `image` (CV_32F in [0, 1]) is the image with the `vessels` mask (CV_8U) and a
 * 2-pixel margin around it filled in from the surroundings (cv::inpaint, Telea), so that the
 * vessels' own spectrum does not count. */
BackgroundSpectrum MeasureBackgroundSpectrum(const cv::Mat & image, const cv::Mat & vessels);

} // namespace vdrr

#endif
