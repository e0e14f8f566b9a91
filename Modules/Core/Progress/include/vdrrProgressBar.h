#ifndef vdrrProgressBar_h
#define vdrrProgressBar_h

#include "itkProcessObject.h"

#include <cstdio>
#include <string>

namespace vdrr
{

/** \class ProgressBar
 * \brief A text progress bar, `label [#####     ]  42% detail`, redrawn in place on one line.
 *
 * One bar for every program, so that they all look alike and none writes its own: a caller feeds
 * it fractions (Update), or it follows an ITK filter's ProgressEvent for its lifetime. It draws
 * only on a terminal (by default stderr, when isatty says so), so logs and tests see nothing of
 * it; the line is ended when the bar goes.
 */
class ProgressBar
{
public:
  /** A bar fed by Update; `stream` is where it draws (a terminal or nothing). */
  explicit ProgressBar(std::string label, std::FILE * stream = stderr);
  /** A bar following `process`'s ProgressEvent until the bar goes (`process` must outlive it). */
  ProgressBar(itk::ProcessObject * process, std::string label, std::FILE * stream = stderr);
  ~ProgressBar();
  ProgressBar(const ProgressBar &) = delete;
  ProgressBar & operator=(const ProgressBar &) = delete;

  /** Whether the bar draws: its stream is a terminal. */
  bool IsActive() const { return m_Stream != nullptr; }

  /** Redraw with `fraction` (clamped to [0, 1]) done and `detail` after the percentage. */
  void Update(double fraction, const std::string & detail = "");

private:
  std::string m_Label;
  std::FILE * m_Stream = nullptr; ///< null when not a terminal
  itk::ProcessObject * m_Process = nullptr;
  unsigned long m_Tag = 0;
  bool m_Drawn = false;
};

} // namespace vdrr

#endif
