#include "vdrrProgressBar.h"

#include "itkCastImageFilter.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <string>
#include <unistd.h>

namespace
{

/** A pseudo-terminal: the bar draws on its slave side, the test reads the master side. */
struct PseudoTerminal
{
  int master = -1;
  std::FILE * slave = nullptr;

  PseudoTerminal()
  {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0)
    {
      return;
    }
    slave = std::fopen(ptsname(master), "w");
  }
  ~PseudoTerminal()
  {
    if (slave)
    {
      std::fclose(slave);
    }
    if (master >= 0)
    {
      close(master);
    }
  }
  std::string Read() const
  {
    std::fflush(slave);
    std::string text;
    char buffer[4096];
    fcntl(master, F_SETFL, O_NONBLOCK);
    for (ssize_t n; (n = read(master, buffer, sizeof(buffer))) > 0;)
    {
      text.append(buffer, static_cast<std::size_t>(n));
    }
    return text;
  }
};

TEST(ProgressBar, DrawsOnATerminalAndEndsTheLine)
{
  PseudoTerminal terminal;
  if (!terminal.slave)
  {
    GTEST_SKIP() << "no pseudo-terminal here";
  }
  {
    vdrr::ProgressBar bar("rendering", terminal.slave);
    ASSERT_TRUE(bar.IsActive());
    bar.Update(0.5, "3/6 views");
    bar.Update(2.0);
  }
  const std::string text = terminal.Read();
  EXPECT_NE(text.find("rendering [####################                    ]  50% 3/6 views"), std::string::npos)
    << text;
  EXPECT_NE(text.find("rendering [########################################] 100%"), std::string::npos) << text;
  // The terminal turns the final newline into CR LF.
  EXPECT_EQ(text.back(), '\n');
}

TEST(ProgressBar, FollowsAProcessObject)
{
  PseudoTerminal terminal;
  if (!terminal.slave)
  {
    GTEST_SKIP() << "no pseudo-terminal here";
  }
  using ImageType = itk::Image<float, 2>;
  auto process = itk::CastImageFilter<ImageType, ImageType>::New();
  {
    vdrr::ProgressBar bar(process.GetPointer(), "filter", terminal.slave);
    process->UpdateProgress(0.25f);
  }
  process->UpdateProgress(0.75f); // no longer followed
  const std::string text = terminal.Read();
  EXPECT_NE(text.find("filter ["), std::string::npos) << text;
  EXPECT_NE(text.find(" 25%"), std::string::npos) << text;
  EXPECT_EQ(text.find(" 75%"), std::string::npos) << text;
}

TEST(ProgressBar, DrawsNothingWhenNotATerminal)
{
  std::FILE * file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    vdrr::ProgressBar bar("rendering", file);
    EXPECT_FALSE(bar.IsActive());
    bar.Update(0.5);
  }
  EXPECT_EQ(std::ftell(file), 0);
  std::fclose(file);
}

} // namespace
