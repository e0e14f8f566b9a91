// WebDataset: POSIX tar shards whose members are grouped by sample key (`KEY.png`, `KEY.mask.png`,
// `KEY.labels.png`, `KEY.json`), written with libarchive. Every header is fixed (mode 0644, owner 0,
// time 0), so the same dataset gives the same bytes.
#include "vdrrDatasetWriters.h"

#include "vdrrInputError.h"

#include <archive.h>
#include <archive_entry.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace vdrr
{

namespace
{

/** One tar file being written. */
class TarShard
{
public:
  explicit TarShard(const std::filesystem::path & file)
    : m_File(file.string())
    , m_Archive(archive_write_new())
  {
    if (!m_Archive || archive_write_set_format_pax_restricted(m_Archive) != ARCHIVE_OK ||
        archive_write_open_filename(m_Archive, m_File.c_str()) != ARCHIVE_OK)
    {
      Fail("cannot open for writing");
    }
  }
  ~TarShard()
  {
    if (m_Archive)
    {
      archive_write_free(m_Archive);
    }
  }
  TarShard(const TarShard &) = delete;
  TarShard & operator=(const TarShard &) = delete;

  void Add(const std::string & name, const std::string & bytes)
  {
    const std::unique_ptr<archive_entry, void (*)(archive_entry *)> entry(archive_entry_new(), archive_entry_free);
    archive_entry_set_pathname(entry.get(), name.c_str());
    archive_entry_set_size(entry.get(), static_cast<la_int64_t>(bytes.size()));
    archive_entry_set_filetype(entry.get(), AE_IFREG);
    archive_entry_set_perm(entry.get(), 0644);
    archive_entry_set_mtime(entry.get(), 0, 0);
    archive_entry_set_uid(entry.get(), 0);
    archive_entry_set_gid(entry.get(), 0);
    if (archive_write_header(m_Archive, entry.get()) != ARCHIVE_OK ||
        archive_write_data(m_Archive, bytes.data(), bytes.size()) != static_cast<la_ssize_t>(bytes.size()))
    {
      Fail("cannot write " + name);
    }
    m_Bytes += static_cast<double>(bytes.size());
  }

  double Close()
  {
    if (archive_write_close(m_Archive) != ARCHIVE_OK)
    {
      Fail("cannot finish the archive");
    }
    return m_Bytes;
  }

private:
  [[noreturn]] void Fail(const std::string & what)
  {
    const char * reason = m_Archive ? archive_error_string(m_Archive) : nullptr;
    throw InputError(m_File, "", what + (reason ? std::string(": ") + reason : std::string()));
  }

  std::string m_File;
  archive * m_Archive;
  double m_Bytes = 0;
};

} // namespace

DatasetExportSummary
WriteWebDataset(const FinishedDataset & dataset,
                const std::filesystem::path & output,
                const DatasetExportOptions & options)
{
  std::filesystem::create_directories(output);
  const auto & images = dataset.Images();
  const std::size_t perShard = std::max(1u, options.samplesPerShard);
  DatasetExportSummary summary;
  std::unique_ptr<TarShard> shard;
  const auto & root = dataset.Directory();
  for (std::size_t i = 0; i < images.size(); ++i)
  {
    if (i % perShard == 0)
    {
      if (shard)
      {
        summary.bytes += shard->Close();
      }
      char name[32];
      std::snprintf(name, sizeof(name), "shard-%06zu.tar", i / perShard);
      shard = std::make_unique<TarShard>(output / name);
      ++summary.files;
    }
    const DatasetImageEntry & e = images[i];
    const std::filesystem::path folder = root / e.folder;
    shard->Add(e.key + ".png", ReadDatasetFile(root / e.image));
    shard->Add(e.key + ".mask.png", ReadDatasetFile(folder / "mask.png"));
    shard->Add(e.key + ".labels.png", ReadDatasetFile(folder / "labels.png"));
    const ProjectionView & view = dataset.Geometry().View(e.view);
    nlohmann::ordered_json meta;
    meta["image"] = e.image;
    meta["tree"] = e.tree;
    meta["view"] = e.view;
    meta["view_name"] = view.Name();
    meta["noise_draw"] = e.draw;
    meta["noise_seed"] = e.noiseSeed;
    nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
    const auto p = view.ProjectionMatrix();
    for (int r = 0; r < 3; ++r)
    {
      matrix.push_back({ p(r, 0), p(r, 1), p(r, 2), p(r, 3) });
    }
    meta["matrix"] = matrix;
    meta["spacing_mm"] = { view.Detector().spacing[0], view.Detector().spacing[1] };
    meta["centrelines"] = nlohmann::json::parse(ReadDatasetFile(folder / "centrelines.json"));
    shard->Add(e.key + ".json", meta.dump() + "\n");
    ++summary.samples;
  }
  if (shard)
  {
    summary.bytes += shard->Close();
  }
  return summary;
}

} // namespace vdrr
