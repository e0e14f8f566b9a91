#include "vdrrAngiogramOutputs.h"

#include "vdrrCentrelineProjection.h"

#include "itkImageFileWriter.h"

#include <cstdio>

namespace vdrr
{

namespace
{

std::string
Numbered(const std::string & prefix, unsigned view, const char * suffix, bool numbered = true)
{
  if (!numbered)
  {
    return prefix + (suffix[0] == '-' ? suffix + 1 : suffix);
  }
  char number[16];
  std::snprintf(number, sizeof(number), "%03u", view);
  return prefix + "view-" + number + suffix;
}

} // namespace

std::string
AngiogramFileNames::Image(unsigned view) const
{
  return Numbered(prefix, view, ".png");
}
std::string
AngiogramFileNames::Mask(unsigned view) const
{
  return Numbered(prefix, view, "-mask.png", numberViews);
}
std::string
AngiogramFileNames::Labels(unsigned view) const
{
  return Numbered(prefix, view, "-labels.png", numberViews);
}
std::string
AngiogramFileNames::Depth(unsigned view) const
{
  return Numbered(prefix, view, "-depth.mha", numberViews);
}
std::string
AngiogramFileNames::Centrelines(unsigned view) const
{
  return Numbered(prefix, view, "-centrelines.json", numberViews);
}
std::string
AngiogramFileNames::Iodine() const
{
  return prefix + "iodine.mha";
}

template<typename TImage>
void
WriteImage(const TImage * image, const std::string & file)
{
  auto writer = itk::ImageFileWriter<TImage>::New();
  writer->SetInput(image);
  writer->SetFileName(file);
  writer->SetUseCompression(true);
  writer->Update();
}

template void WriteImage(const itk::Image<unsigned char, 2> *, const std::string &);
template void WriteImage(const itk::Image<unsigned short, 2> *, const std::string &);
template void WriteImage(const itk::Image<float, 2> *, const std::string &);
template void WriteImage(const itk::Image<float, 3> *, const std::string &);

void
StageDisplayedView(StagedOutputs & outputs,
                   const std::filesystem::path & file,
                   const AngiogramRenderer::DisplayedView & view)
{
  outputs.Stage(file,
                [&](const std::string & path)
                {
                  if (view.image16)
                  {
                    WriteImage(view.image16.GetPointer(), path);
                  }
                  else
                  {
                    WriteImage(view.image.GetPointer(), path);
                  }
                });
}

void
StageAngiogramFrame(StagedOutputs & outputs,
                    const std::filesystem::path & directory,
                    const AngiogramFileNames & names,
                    const AngiogramRenderer::Frame & frame,
                    const std::vector<AngiogramRenderer::DisplayedView> & images,
                    const CompiledScene & vessels,
                    const ProjectionGeometry & geometry)
{
  for (unsigned v = 0; v < images.size(); ++v)
  {
    StageDisplayedView(outputs, directory / names.Image(v), images[v]);
  }
  outputs.Stage(directory / names.Iodine(),
                [&](const std::string & path) { WriteImage(frame.iodine.GetPointer(), path); });
  if (!frame.labels)
  {
    return;
  }
  for (unsigned v = 0; v < geometry.NumberOfViews(); ++v)
  {
    StageAngiogramViewLabels(outputs, directory, names, frame, v, vessels, geometry);
  }
}

void
StageAngiogramViewLabels(StagedOutputs & outputs,
                         const std::filesystem::path & directory,
                         const AngiogramFileNames & names,
                         const AngiogramRenderer::Frame & frame,
                         unsigned v,
                         const CompiledScene & vessels,
                         const ProjectionGeometry & geometry)
{
  using MaskType = itk::Image<unsigned char, 2>;
  using LabelType = itk::Image<unsigned short, 2>;
  {
    const auto cylinders = ExtractView<std::int32_t>(frame.labels.GetPointer(), v);
    auto mask = MaskType::New();
    auto labels = LabelType::New();
    for (itk::ImageBase<2> * image :
         { static_cast<itk::ImageBase<2> *>(mask), static_cast<itk::ImageBase<2> *>(labels) })
    {
      image->CopyInformation(cylinders);
      image->SetRegions(cylinders->GetLargestPossibleRegion());
    }
    mask->Allocate();
    labels->Allocate();
    const std::size_t n = cylinders->GetLargestPossibleRegion().GetNumberOfPixels();
    const std::int32_t * c = cylinders->GetBufferPointer();
    for (std::size_t i = 0; i < n; ++i)
    {
      mask->GetBufferPointer()[i] = c[i] >= 0 ? 255 : 0;
      // Cylinder index + 1; a 16-bit PNG holds 65534 cylinders, far more than any tree has.
      labels->GetBufferPointer()[i] =
        static_cast<unsigned short>(c[i] >= 0 ? std::min<std::int32_t>(c[i] + 1, 65535) : 0);
    }
    outputs.Stage(directory / names.Mask(v), [&](const std::string & path) { WriteImage(mask.GetPointer(), path); });
    outputs.Stage(directory / names.Labels(v),
                  [&](const std::string & path) { WriteImage(labels.GetPointer(), path); });
    const auto depth = ExtractView<float>(frame.depth.GetPointer(), v);
    outputs.Stage(directory / names.Depth(v), [&](const std::string & path) { WriteImage(depth.GetPointer(), path); });
    const auto centrelines = ProjectCentrelines(vessels, geometry.View(v));
    outputs.StageText(directory / names.Centrelines(v),
                      CentrelinesToJson(geometry.View(v), centrelines).dump(1) + "\n");
  }
}

} // namespace vdrr
