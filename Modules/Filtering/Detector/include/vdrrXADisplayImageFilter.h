#ifndef vdrrXADisplayImageFilter_h
#define vdrrXADisplayImageFilter_h

#include "itkImage.h"
#include "itkImageToImageFilter.h"

#include "vdrrValueRange.h"

#include <vector>

namespace vdrr
{

/** \struct XADisplayRanges
 * \brief The display's window limits, declared once: the filter checks its parameters against them
 * and the imaging settings' table (`display.*`) takes the same ranges, so that the two cannot
 * differ. A white end lies above its black end: its range starts at the black one.
 */
struct XADisplayRanges
{
  /** [0, 100) */
  static ValueRange BlackPercentile() { return ValueRange::RightOpen(0, 100); }
  /** (black, 100] */
  static ValueRange WhitePercentile(double black) { return ValueRange::LeftOpen(black, 100); }
  /** [0, 1), a fraction of the output's full scale */
  static ValueRange OutputMinimum() { return ValueRange::RightOpen(0, 1); }
  /** (minimum, 1] */
  static ValueRange OutputMaximum(double minimum) { return ValueRange::LeftOpen(minimum, 1); }
};

/** \class XADisplayImageFilter
 * \brief The clinical XA display of detected quanta: log, edge enhancement, window/level, gamma,
 * to 8 or 16 bits.
 *
 * Input: the detector's signal N (itk::Image<float, 2>, quanta or, noise-free, relative to I0).
 *  1. L = ln N (values <= 0 take the smallest positive value): the display is proportional to the
 *     log of the signal, so attenuation adds and vessels are dark, as on an XA system.
 *  2. Optional unsharp-mask edge enhancement, L' = L + s·(L − G_σ ∗ L), strength s >= 0 and kernel
 *     sigma σ in mm (XA systems sharpen vessel edges this way).
 *  3. Window: black and white levels either from percentiles of L' over the image (defaults: black
 *     at the 0.5th, white at the 99.5th percentile, linear interpolation between order statistics)
 *     or fixed (SetUseFixedWindow, levels in the input's units, 0 < black <= white); v = (L' −
 *     black)/(white − black) clamped to [0, 1]. A flat image's percentiles give white == black and
 *     v = 0.5; a fixed window may be such a window, so that a window taken from a flat frame (a run
 *     holds the window of one frame) shows the others the same way.
 *  4. Gamma: v^γ (γ < 1 brightens the dark end); 5. rounding to 0..max of the output pixel type.
 * Deterministic: no randomness, and the result does not depend on the number of threads.
 */
template<typename TOutputImage>
class XADisplayImageFilter : public itk::ImageToImageFilter<itk::Image<float, 2>, TOutputImage>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(XADisplayImageFilter);
  using Self = XADisplayImageFilter;
  using InputImageType = itk::Image<float, 2>;
  using OutputImageType = TOutputImage;
  using OutputPixelType = typename TOutputImage::PixelType;
  using Superclass = itk::ImageToImageFilter<InputImageType, TOutputImage>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self) itkTypeMacro(XADisplayImageFilter, itk::ImageToImageFilter);

  /** Percentiles (0..100) of the log image for black and white (defaults 0.5 and 99.5). */
  itkSetMacro(BlackPercentile, double);
  itkGetConstMacro(BlackPercentile, double);
  itkSetMacro(WhitePercentile, double);
  itkGetConstMacro(WhitePercentile, double);
  /** Use BlackLevel/WhiteLevel (input units, e.g. quanta) instead of percentiles. */
  itkSetMacro(UseFixedWindow, bool);
  itkGetConstMacro(UseFixedWindow, bool);
  itkBooleanMacro(UseFixedWindow);
  itkSetMacro(BlackLevel, double);
  itkGetConstMacro(BlackLevel, double);
  itkSetMacro(WhiteLevel, double);
  itkGetConstMacro(WhiteLevel, double);
  /** Display gamma γ in v^γ (default 1). */
  itkSetMacro(Gamma, double);
  itkGetConstMacro(Gamma, double);
  /** Unsharp-mask strength s (default 0: off) and kernel sigma in mm (default 1). */
  /** The grey levels, as fractions of the output's full scale, that black and white map to (0 and 1
   * by default). A clinical XA frame keeps its image within a part of the scale (about 0.1 to 0.8 in
   * the reference angiograms): set them to match a system's look. */
  itkSetMacro(OutputMinimum, double);
  itkGetConstMacro(OutputMinimum, double);
  itkSetMacro(OutputMaximum, double);
  itkGetConstMacro(OutputMaximum, double);

  itkSetMacro(EdgeEnhancement, double);
  itkGetConstMacro(EdgeEnhancement, double);
  itkSetMacro(EdgeEnhancementSigmaMm, double);
  itkGetConstMacro(EdgeEnhancementSigmaMm, double);

  /** After Update: the black and white levels used, in the input's units (exp of the log levels). */
  itkGetConstMacro(AppliedBlackLevel, double);
  itkGetConstMacro(AppliedWhiteLevel, double);

protected:
  XADisplayImageFilter() = default;
  ~XADisplayImageFilter() override = default;

  void GenerateInputRequestedRegion() override;
  void EnlargeOutputRequestedRegion(itk::DataObject * output) override;
  void GenerateData() override;
  void PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_BlackPercentile = 0.5;
  double m_WhitePercentile = 99.5;
  bool m_UseFixedWindow = false;
  double m_BlackLevel = 1;
  double m_WhiteLevel = 2000;
  double m_Gamma = 1;
  double m_OutputMinimum = 0;
  double m_OutputMaximum = 1;
  double m_EdgeEnhancement = 0;
  double m_EdgeEnhancementSigmaMm = 1;
  double m_AppliedBlackLevel = 0;
  double m_AppliedWhiteLevel = 0;
};

using XADisplay8ImageFilter = XADisplayImageFilter<itk::Image<unsigned char, 2>>;
using XADisplay16ImageFilter = XADisplayImageFilter<itk::Image<unsigned short, 2>>;

extern template class XADisplayImageFilter<itk::Image<unsigned char, 2>>;
extern template class XADisplayImageFilter<itk::Image<unsigned short, 2>>;

/** The p-th percentile (0..100) of values, linear between order statistics (rank p/100·(n − 1)),
 * as the display computes it. values is reordered. */
double Percentile(std::vector<double> & values, double p);

} // namespace vdrr

#endif
