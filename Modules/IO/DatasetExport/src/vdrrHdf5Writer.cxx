// HDF5 (the C library, Debian's libhdf5-dev): one file holding the dataset as arrays, each image
// a chunk, deflate-compressed (level 1): /images (N, rows, columns) as the PNGs hold them (8 or 16 bits),
// with labels also /masks (uint8, 0/1) and /labels (uint16, cylinder + 1), /matrices (N, 3, 4)
// float64 (world mm to homogeneous pixel indices (column, row)), and the index columns /tree,
// /view, /noise_draw, /noise_seed; the file's attributes say its format and the pixel spacing.
#include "vdrrDatasetWriters.h"

#include "vdrrInputError.h"

#include <hdf5.h>

#include <vector>

namespace vdrr
{

namespace
{

/** An HDF5 handle closed with its own function when it goes. */
class Handle
{
public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string & file, const char * what)
    : m_Id(id)
    , m_Close(close)
  {
    if (id < 0)
    {
      throw InputError(file, what, "HDF5 could not create it");
    }
  }
  ~Handle() { m_Close(m_Id); }
  Handle(const Handle &) = delete;
  Handle & operator=(const Handle &) = delete;
  operator hid_t() const { return m_Id; }

private:
  hid_t m_Id;
  herr_t (*m_Close)(hid_t);
};

/** A dataset of `dims`, chunked by its first axis (one image) and compressed. */
class Array
{
public:
  /** `deflate`: the compression level (0: none, for noisy images that would not shrink). */
  Array(hid_t file,
        const std::string & fileName,
        const char * name,
        hid_t type,
        std::vector<hsize_t> dims,
        unsigned deflate = 1)
    : m_FileName(fileName)
    , m_Deflate(deflate)
    , m_Name(name)
    , m_Type(type)
    , m_Dims(std::move(dims))
    , m_Space(H5Screate_simple(static_cast<int>(m_Dims.size()), m_Dims.data(), nullptr), H5Sclose, fileName, name)
    , m_Properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, fileName, name)
    , m_Set(Create(file), H5Dclose, fileName, name)
  {
  }

  /** Write row `i` (one image, one matrix, one number) from `data`. */
  void WriteRow(hsize_t i, const void * data)
  {
    std::vector<hsize_t> start(m_Dims.size(), 0);
    std::vector<hsize_t> count = m_Dims;
    start[0] = i;
    count[0] = 1;
    Handle file(H5Dget_space(m_Set), H5Sclose, m_FileName, m_Name.c_str());
    Handle memory(
      H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose, m_FileName, m_Name.c_str());
    if (H5Sselect_hyperslab(file, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0 ||
        H5Dwrite(m_Set, m_Type, memory, file, H5P_DEFAULT, data) < 0)
    {
      throw InputError(m_FileName, m_Name, "HDF5 could not write row " + std::to_string(i));
    }
  }

private:
  hid_t Create(hid_t file)
  {
    std::vector<hsize_t> chunk = m_Dims;
    chunk[0] = 1;
    if (m_Dims.size() == 1)
    {
      chunk[0] = std::min<hsize_t>(m_Dims[0], 65536);
    }
    if (m_Dims[0] > 0)
    {
      H5Pset_chunk(m_Properties, static_cast<int>(chunk.size()), chunk.data());
      if (m_Deflate > 0)
      {
        H5Pset_deflate(m_Properties, m_Deflate);
      }
    }
    return H5Dcreate2(file, m_Name.c_str(), m_Type, m_Space, H5P_DEFAULT, m_Properties, H5P_DEFAULT);
  }

  std::string m_FileName;
  unsigned m_Deflate;
  std::string m_Name;
  hid_t m_Type;
  std::vector<hsize_t> m_Dims;
  Handle m_Space;
  Handle m_Properties;
  Handle m_Set;
};

void
Attribute(hid_t object, const std::string & file, const char * name, const std::string & value)
{
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, file, name);
  H5Tset_size(type, value.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, file, name);
  Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, file, name);
  H5Awrite(attribute, type, value.c_str());
}

void
Attribute(hid_t object, const std::string & file, const char * name, const std::vector<double> & values)
{
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, file, name);
  Handle attribute(H5Acreate2(object, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, file, name);
  H5Awrite(attribute, H5T_NATIVE_DOUBLE, values.data());
}

} // namespace

DatasetExportSummary
WriteHdf5Dataset(const FinishedDataset & dataset, const std::filesystem::path & output)
{
  const std::string name = output.string();
  const auto & images = dataset.Images();
  const auto & root = dataset.Directory();
  const auto & detector = dataset.Geometry().Detector();
  const hsize_t n = images.size();
  const hsize_t rows = detector.size[1];
  const hsize_t columns = detector.size[0];
  // The images' bit depth: the first one's (a dataset's images all have the one display's).
  const cv::Mat first = ReadDatasetPng(root / images.front().image);
  const bool sixteen = first.depth() == CV_16U;

  Handle file(H5Fcreate(name.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, name, "");
  Attribute(file, name, "format", "vesseldrr-dataset-hdf5/1");
  Attribute(file, name, "source", dataset.Manifest().file);
  Attribute(file, name, "spacing_mm", std::vector<double> { detector.spacing[0], detector.spacing[1] });
  // Deflate level 1 everywhere: on 10^4 noisy 512² images it saved 38% of the disk (1.6 against
  // 2.6 GB) for 1.7× the time of none; level 4 saved 4% more for 2.9×.
  Array imageArray(file, name, "images", sixteen ? H5T_NATIVE_UINT16 : H5T_NATIVE_UINT8, { n, rows, columns });
  std::optional<Array> masks;
  std::optional<Array> labels;
  if (dataset.HasLabels())
  {
    masks.emplace(file, name, "masks", H5T_NATIVE_UINT8, std::vector<hsize_t> { n, rows, columns });
    labels.emplace(file, name, "labels", H5T_NATIVE_UINT16, std::vector<hsize_t> { n, rows, columns });
  }
  Array matrices(file, name, "matrices", H5T_NATIVE_DOUBLE, { n, 3, 4 });
  Array trees(file, name, "tree", H5T_NATIVE_UINT32, { n });
  Array views(file, name, "view", H5T_NATIVE_UINT32, { n });
  Array draws(file, name, "noise_draw", H5T_NATIVE_UINT32, { n });
  Array seeds(file, name, "noise_seed", H5T_NATIVE_UINT32, { n });
  DatasetExportSummary summary;
  for (hsize_t i = 0; i < n; ++i)
  {
    const DatasetImageEntry & e = images[i];
    const cv::Mat image = ReadDatasetPng(root / e.image);
    if (static_cast<hsize_t>(image.rows) != rows || static_cast<hsize_t>(image.cols) != columns ||
        (image.depth() == CV_16U) != sixteen)
    {
      throw InputError((root / e.image).string(), "", "differs in size or bit depth from the dataset's first image");
    }
    imageArray.WriteRow(i, image.ptr());
    if (masks)
    {
      const cv::Mat mask = ReadDatasetMask(root / e.folder / "mask.png");
      masks->WriteRow(i, mask.ptr());
      cv::Mat label = ReadDatasetPng(root / e.folder / "labels.png");
      label.convertTo(label, CV_16U);
      labels->WriteRow(i, label.ptr());
    }
    const auto p = dataset.Geometry().View(e.view).ProjectionMatrix();
    double m[12];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        m[4 * r + c] = p(r, c);
    matrices.WriteRow(i, m);
    const std::uint32_t index[4] = { e.tree, e.view, e.draw, e.noiseSeed };
    trees.WriteRow(i, &index[0]);
    views.WriteRow(i, &index[1]);
    draws.WriteRow(i, &index[2]);
    seeds.WriteRow(i, &index[3]);
    ++summary.samples;
  }
  summary.files = 1;
  return summary;
}

} // namespace vdrr
