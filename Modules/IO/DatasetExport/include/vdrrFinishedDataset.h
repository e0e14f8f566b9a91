#ifndef vdrrFinishedDataset_h
#define vdrrFinishedDataset_h

// A finished vdrr-dataset folder as the exporters read it: its manifest as run (`manifest.json`),
// its views, every image with its label files and view matrix, and the label categories (a
// generated tree's vessels by name, or a tree file's cylinder names) that COCO and the label maps
// number.

#include "vdrrDataset.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vdrr
{

/** One image of a dataset: where it and its labels lie, relative to the dataset's folder. */
struct DatasetImageEntry
{
  unsigned tree = 0;
  unsigned view = 0;
  unsigned draw = 0;
  std::uint32_t noiseSeed = 0;
  std::string key;    ///< `tree-000_view-001_image-02`: a name without dots (WebDataset's sample key)
  std::string image;  ///< `tree-000/view-001/image-02.png`
  std::string folder; ///< `tree-000/view-001`: the item's folder, with mask.png, labels.png, ...
};

/** \class FinishedDataset
 * \brief A dataset folder whose every item is finished (its index.csv written), read back. */
class FinishedDataset
{
public:
  /** Read `directory`; throws vdrr::InputError naming the folder when it is no finished dataset (no
   * index.csv or manifest.json, a manifest that does not read, an item without its marker). */
  explicit FinishedDataset(const std::filesystem::path & directory);

  const std::filesystem::path & Directory() const { return m_Directory; }
  const DatasetManifest & Manifest() const { return m_Manifest; }
  const ProjectionGeometry & Geometry() const { return m_Geometry; }
  const std::vector<DatasetImageEntry> & Images() const { return m_Images; }
  /** Whether the images come with labels (mask.png, labels.png, centrelines.json). */
  bool HasLabels() const { return m_Manifest.imaging.labels; }

  /** Label categories over the whole dataset: a generated tree's vessels (its topology's
   * `vessel`: LAD, LCx, D1, ...) or a tree file's cylinder names, sorted by name, then "device"
   * (the guiding catheter and guidewire, labelled after the vessels). */
  const std::vector<std::string> & Categories() const { return m_Categories; }
  /** The category index of "device", Categories()'s last. */
  int DeviceCategory() const { return static_cast<int>(m_Categories.size()) - 1; }
  /** For an item, the category index (into Categories()) of each label-map value: element k is
   * the category of label k + 1 (cylinder k), read from the item's centrelines.json; labels after
   * those are the devices'. */
  std::vector<int> LabelCategories(unsigned tree, unsigned view) const;

private:
  /** A tree's cylinder names → category names (its topology's vessels, where it has one). */
  std::map<std::string, std::string> ReadTreeCategories(unsigned tree) const;

  std::filesystem::path m_Directory;
  DatasetManifest m_Manifest;
  ProjectionGeometry m_Geometry;
  std::vector<DatasetImageEntry> m_Images;
  std::vector<std::string> m_Categories;
  std::vector<std::map<std::string, std::string>> m_TreeCategories; ///< ReadTreeCategories, per tree
};

} // namespace vdrr

#endif
