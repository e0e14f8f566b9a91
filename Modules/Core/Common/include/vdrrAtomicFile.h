#ifndef vdrrAtomicFile_h
#define vdrrAtomicFile_h

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace vdrr
{

/** A sibling temporary name for `target`, in the same directory so that the rename is atomic. */
inline std::filesystem::path
TemporarySibling(const std::filesystem::path & target)
{
  std::random_device device;
  const auto tag = std::to_string(device() % 1000000u);
  // Keep the extension last: ITK picks its image IO by the file name's extension.
  return target.parent_path() / (".tmp-" + tag + "-" + target.filename().string());
}

/** Write a file by calling `write(temporaryPath)`, then renaming onto `target`. On any exception
 * the temporary is removed and `target` is left untouched, so a failed run leaves nothing half-written. */
inline void
WriteFileAtomically(const std::filesystem::path & target, const std::function<void(const std::string &)> & write)
{
  const std::filesystem::path temporary = TemporarySibling(target);
  try
  {
    write(temporary.string());
    std::filesystem::rename(temporary, target);
  }
  catch (...)
  {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

/** Write text through a temporary file and rename. */
inline void
WriteTextFileAtomically(const std::filesystem::path & target, const std::string & text)
{
  WriteFileAtomically(target,
                      [&](const std::string & path)
                      {
                        std::ofstream out(path, std::ios::binary | std::ios::trunc);
                        if (!out)
                        {
                          throw std::runtime_error(path + ": cannot open for writing");
                        }
                        out << text;
                        out.close();
                        if (!out)
                        {
                          throw std::runtime_error(path + ": write failed");
                        }
                      });
}

/** \class StagedOutputs
 * \brief A set of output files that appear together or not at all: each is written to a
 * temporary sibling by Stage(); Commit() renames them all into place. If Commit() is never
 * reached (an exception, an interrupted run) the destructor removes the temporaries and no
 * existing output is touched.
 */
class StagedOutputs
{
public:
  StagedOutputs() = default;
  StagedOutputs(const StagedOutputs &) = delete;
  StagedOutputs & operator=(const StagedOutputs &) = delete;
  ~StagedOutputs()
  {
    std::error_code ignored;
    for (const auto & [temporary, target] : m_Staged)
    {
      std::filesystem::remove(temporary, ignored);
    }
  }

  /** Write `target`'s content now, under a temporary name, by calling write(temporaryPath). */
  void Stage(const std::filesystem::path & target, const std::function<void(const std::string &)> & write)
  {
    const std::filesystem::path temporary = TemporarySibling(target);
    m_Staged.emplace_back(temporary, target);
    write(temporary.string());
  }

  void StageText(const std::filesystem::path & target, const std::string & text)
  {
    Stage(target,
          [&](const std::string & path)
          {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out << text;
            out.close();
            if (!out)
            {
              throw std::runtime_error(path + ": write failed");
            }
          });
  }

  /** Rename every staged file onto its target. */
  void Commit()
  {
    for (const auto & [temporary, target] : m_Staged)
    {
      std::filesystem::rename(temporary, target);
    }
    m_Staged.clear();
  }

private:
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> m_Staged;
};

} // namespace vdrr

#endif
