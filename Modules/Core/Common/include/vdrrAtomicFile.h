#ifndef vdrrAtomicFile_h
#define vdrrAtomicFile_h

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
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

  /** One output of StageConcurrently(): its target and how to write it. */
  struct Write
  {
    std::filesystem::path target;
    std::function<void(const std::string &)> write;
  };

  /** Stage() for several outputs at once, on up to `threads` threads (0: one per core): image
   * encoders are single-threaded, so a render's PNGs and stacks are written side by side. Every
   * write runs, even after one fails; then the first failure is rethrown. The writes must not
   * share mutable state. */
  void StageConcurrently(const std::vector<Write> & writes, unsigned threads = 0)
  {
    std::vector<std::string> temporaries;
    for (const Write & w : writes)
    {
      const std::filesystem::path temporary = TemporarySibling(w.target);
      m_Staged.emplace_back(temporary, w.target);
      temporaries.push_back(temporary.string());
    }
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const auto workers = static_cast<unsigned>(std::min<std::size_t>(writes.size(), threads > 0 ? threads : cores));
    std::atomic<std::size_t> next { 0 };
    std::vector<std::exception_ptr> failures(writes.size());
    const auto work = [&]()
    {
      for (std::size_t i = next++; i < writes.size(); i = next++)
      {
        try
        {
          writes[i].write(temporaries[i]);
        }
        catch (...)
        {
          failures[i] = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < workers; ++t)
    {
      pool.emplace_back(work);
    }
    work();
    for (std::thread & t : pool)
    {
      t.join();
    }
    for (const std::exception_ptr & failure : failures)
    {
      if (failure)
      {
        std::rethrow_exception(failure);
      }
    }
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
