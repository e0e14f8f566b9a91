#include "vdrrApplication.h"

#include "vdrrInputError.h"

#include "itkCommand.h"
#include "itkExtractImageFilter.h"
#include "itkImageFileWriter.h"
#include "itkIntensityWindowingImageFilter.h"

#include <cstdio>
#include <iostream>
#include <unistd.h>

namespace vdrr
{

int
RunApplication(const char * program, const std::function<int()> & body)
{
  try
  {
    return body();
  }
  catch (const itk::ExceptionObject & e)
  {
    // ITK's own description, without the file/line of the library source it came from.
    std::cerr << program << ": error: " << e.GetDescription() << '\n';
  }
  catch (const std::exception & e)
  {
    std::cerr << program << ": error: " << e.what() << '\n';
  }
  return 1;
}

ProgressBar::ProgressBar(itk::ProcessObject * process, std::string label)
  : m_Process(process)
{
  if (!isatty(fileno(stderr)))
  {
    return;
  }
  m_Active = true;
  auto observer = itk::CStyleCommand::New();
  struct Context
  {
    itk::ProcessObject * process;
    std::string label;
  };
  auto * context = new Context{ process, std::move(label) };
  observer->SetClientData(context);
  observer->SetClientDataDeleteCallback([](void * data) { delete static_cast<Context *>(data); });
  observer->SetCallback([](itk::Object *, const itk::EventObject &, void * data) {
    const auto * c = static_cast<Context *>(data);
    const double fraction = c->process->GetProgress();
    constexpr int width = 40;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%%", c->label.c_str(), filled,
                 "########################################", width - filled, "", static_cast<int>(fraction * 100 + 0.5));
    std::fflush(stderr);
  });
  m_Tag = process->AddObserver(itk::ProgressEvent(), observer);
}

ProgressBar::~ProgressBar()
{
  if (m_Active)
  {
    m_Process->RemoveObserver(m_Tag);
    std::fprintf(stderr, "\n");
  }
}

SceneFile
LoadScene(const std::string & file)
{
  return ReadSceneFile(file);
}

std::shared_ptr<const CompiledScene>
CompileScene(const Scene & scene, const std::string & file, const SceneGeometryOptions & options)
{
  try
  {
    return std::make_shared<const CompiledScene>(scene, options);
  }
  catch (const std::invalid_argument & e)
  {
    throw InputError(file, "", e.what());
  }
}

void
WriteViewPng(const itk::Image<float, 3> * stack, unsigned view, float low, float high, const std::string & file)
{
  using StackType = itk::Image<float, 3>;
  using SliceType = itk::Image<float, 2>;
  using PngType = itk::Image<unsigned char, 2>;
  auto extract = itk::ExtractImageFilter<StackType, SliceType>::New();
  extract->SetInput(stack);
  StackType::RegionType region = stack->GetLargestPossibleRegion();
  region.SetIndex(2, view);
  region.SetSize(2, 0);
  extract->SetExtractionRegion(region);
  extract->SetDirectionCollapseToSubmatrix();
  auto window = itk::IntensityWindowingImageFilter<SliceType, PngType>::New();
  window->SetInput(extract->GetOutput());
  window->SetWindowMinimum(low);
  window->SetWindowMaximum(high > low ? high : low + 1);
  window->SetOutputMinimum(0);
  window->SetOutputMaximum(255);
  auto writer = itk::ImageFileWriter<PngType>::New();
  writer->SetInput(window->GetOutput());
  writer->SetFileName(file);
  writer->SetImageIO(nullptr);
  writer->Update();
}

} // namespace vdrr
