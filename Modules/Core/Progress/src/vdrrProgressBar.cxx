#include "vdrrProgressBar.h"

#include "itkCommand.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>
#include <utility>

namespace vdrr
{

ProgressBar::ProgressBar(std::string label, std::FILE * stream)
  : m_Label(std::move(label))
  , m_Stream(stream != nullptr && isatty(fileno(stream)) ? stream : nullptr)
{
}

ProgressBar::ProgressBar(itk::ProcessObject * process, std::string label, std::FILE * stream)
  : ProgressBar(std::move(label), stream)
{
  if (!IsActive())
  {
    return;
  }
  m_Process = process;
  auto follow = itk::CStyleCommand::New();
  follow->SetClientData(this);
  follow->SetCallback(
    [](itk::Object * caller, const itk::EventObject &, void * bar)
    { static_cast<ProgressBar *>(bar)->Update(static_cast<itk::ProcessObject *>(caller)->GetProgress()); });
  m_Tag = process->AddObserver(itk::ProgressEvent(), follow);
}

ProgressBar::~ProgressBar()
{
  if (m_Process)
  {
    m_Process->RemoveObserver(m_Tag);
  }
  if (m_Drawn)
  {
    std::fprintf(m_Stream, "\n");
  }
}

void
ProgressBar::Update(double fraction, const std::string & detail)
{
  if (!IsActive())
  {
    return;
  }
  fraction = std::clamp(fraction, 0.0, 1.0);
  constexpr int width = 40;
  const int filled = static_cast<int>(std::lround(fraction * width));
  std::fprintf(m_Stream,
               "\r%s [%.*s%*s] %3d%%%s%s",
               m_Label.c_str(),
               filled,
               "########################################",
               width - filled,
               "",
               static_cast<int>(std::lround(fraction * 100)),
               detail.empty() ? "" : " ",
               detail.c_str());
  std::fflush(m_Stream);
  m_Drawn = true;
}

} // namespace vdrr
