#include "vdrrXADisplayImageFilter.h"

#include "vdrrGreyLevelTransfer.h"
#include "vdrrWideGaussian.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"
#include "itkProgressReporter.h"

#include "vdrrPercentile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vdrr
{

double
Percentile(std::vector<double> & values, double p)
{
  if (values.empty())
  {
    throw InputError("", "display", "expected a non-empty image, got 0 pixels");
  }
  RequireInRange("display.percentile", p, ValueRange::Closed(0, 100), "a percentile");
  return LinearPercentile(values, p);
}

template<typename TOutputImage>
void
XADisplayImageFilter<TOutputImage>::GenerateInputRequestedRegion()
{
  Superclass::GenerateInputRequestedRegion();
  if (auto * input = const_cast<InputImageType *>(this->GetInput()))
  {
    input->SetRequestedRegionToLargestPossibleRegion();
  }
}

template<typename TOutputImage>
void
XADisplayImageFilter<TOutputImage>::EnlargeOutputRequestedRegion(itk::DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  output->SetRequestedRegionToLargestPossibleRegion();
}

template<typename TOutputImage>
void
XADisplayImageFilter<TOutputImage>::GenerateData()
{
  RequireInRange("display.blackPercentile", m_BlackPercentile, XADisplayRanges::BlackPercentile(), "a percentile");
  RequireInRange(
    "display.whitePercentile", m_WhitePercentile, XADisplayRanges::WhitePercentile(m_BlackPercentile), "a percentile");
  RequireInRange("display.gamma", m_Gamma, ValueRange::Above(0), "a gamma");
  RequireInRange("display.outputMinimum", m_OutputMinimum, XADisplayRanges::OutputMinimum(), "a grey level");
  RequireInRange(
    "display.outputMaximum", m_OutputMaximum, XADisplayRanges::OutputMaximum(m_OutputMinimum), "a grey level");
  RequireInRange("display.edgeEnhancement", m_EdgeEnhancement, ValueRange::AtLeast(0), "a strength");
  RequireInRange("display.edgeEnhancementSigmaMm", m_EdgeEnhancementSigmaMm, ValueRange::Above(0), "a sigma", "mm");
  if (m_UseFixedWindow)
  {
    RequireInRange("display.blackLevel", m_BlackLevel, ValueRange::Above(0), "a black level");
    RequireInRange("display.whiteLevel", m_WhiteLevel, ValueRange::AtLeast(m_BlackLevel), "a white level");
  }

  const InputImageType * input = this->GetInput();
  const typename InputImageType::RegionType region = input->GetLargestPossibleRegion();
  itk::ProgressReporter progress(this, 0, 3);

  // 1. Log, with non-positive values at the smallest positive one.
  double floor = std::numeric_limits<double>::infinity();
  for (itk::ImageRegionConstIterator<InputImageType> it(input, region); !it.IsAtEnd(); ++it)
  {
    const double n = it.Get();
    if (std::isnan(n))
    {
      throw InputError("", "display.input", "expected a number at every pixel, got nan");
    }
    if (n > 0)
    {
      floor = std::min(floor, n);
    }
  }
  if (!std::isfinite(floor))
  {
    floor = 1;
  }
  auto logImage = InputImageType::New();
  logImage->CopyInformation(input);
  logImage->SetRegions(region);
  logImage->Allocate();
  {
    itk::ImageRegionConstIterator<InputImageType> in(input, region);
    for (itk::ImageRegionIterator<InputImageType> out(logImage, region); !out.IsAtEnd(); ++out, ++in)
    {
      out.Set(static_cast<float>(std::log(std::max(static_cast<double>(in.Get()), floor))));
    }
  }
  progress.CompletedPixel();

  // 2. Unsharp mask in the log domain.
  if (m_EdgeEnhancement > 0)
  {
    const auto smooth = WideGaussian(logImage, m_EdgeEnhancementSigmaMm, this->GetNumberOfWorkUnits());
    itk::ImageRegionConstIterator<InputImageType> blurred(smooth, region);
    for (itk::ImageRegionIterator<InputImageType> it(logImage, region); !it.IsAtEnd(); ++it, ++blurred)
    {
      const double l = it.Get();
      it.Set(static_cast<float>(l + m_EdgeEnhancement * (l - blurred.Get())));
    }
  }
  progress.CompletedPixel();

  // 3. Window.
  double black = 0;
  double white = 0;
  if (m_UseFixedWindow)
  {
    black = std::log(m_BlackLevel);
    white = std::log(m_WhiteLevel);
  }
  else
  {
    std::vector<double> values;
    values.reserve(region.GetNumberOfPixels());
    for (itk::ImageRegionConstIterator<InputImageType> it(logImage, region); !it.IsAtEnd(); ++it)
    {
      values.push_back(it.Get());
    }
    black = Percentile(values, m_BlackPercentile);
    white = Percentile(values, m_WhitePercentile);
  }
  m_AppliedBlackLevel = std::exp(black);
  m_AppliedWhiteLevel = std::exp(white);

  // 4–5. Gamma and quantisation.
  OutputImageType * output = this->GetOutput();
  output->CopyInformation(input);
  output->SetBufferedRegion(region);
  output->Allocate();
  const GreyLevelTransfer transfer(
    m_Gamma, m_OutputMinimum, m_OutputMaximum, static_cast<double>(std::numeric_limits<OutputPixelType>::max()));
  const float * in = logImage->GetBufferPointer();
  OutputPixelType * out = output->GetBufferPointer();
  const std::size_t pixels = region.GetNumberOfPixels();
  for (std::size_t k = 0; k < pixels; ++k)
  {
    const double v = white > black ? (in[k] - black) / (white - black) : 0.5;
    out[k] = static_cast<OutputPixelType>(transfer.Level(std::clamp(v, 0.0, 1.0)));
  }
  progress.CompletedPixel();
}

template<typename TOutputImage>
void
XADisplayImageFilter<TOutputImage>::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "BlackPercentile: " << m_BlackPercentile << '\n'
     << indent << "WhitePercentile: " << m_WhitePercentile << '\n'
     << indent << "UseFixedWindow: " << m_UseFixedWindow << '\n'
     << indent << "BlackLevel: " << m_BlackLevel << '\n'
     << indent << "WhiteLevel: " << m_WhiteLevel << '\n'
     << indent << "Gamma: " << m_Gamma << '\n'
     << indent << "OutputMinimum: " << m_OutputMinimum << '\n'
     << indent << "OutputMaximum: " << m_OutputMaximum << '\n'
     << indent << "EdgeEnhancement: " << m_EdgeEnhancement << '\n'
     << indent << "EdgeEnhancementSigmaMm: " << m_EdgeEnhancementSigmaMm << '\n'
     << indent << "AppliedBlackLevel: " << m_AppliedBlackLevel << '\n'
     << indent << "AppliedWhiteLevel: " << m_AppliedWhiteLevel << '\n';
}

template class XADisplayImageFilter<itk::Image<unsigned char, 2>>;
template class XADisplayImageFilter<itk::Image<unsigned short, 2>>;

} // namespace vdrr
