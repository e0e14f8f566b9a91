#include "vdrrFinishedDataset.h"

#include "vdrrDatasetTree.h"
#include "vdrrInputError.h"
#include "vdrrJsonParser.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace vdrr
{

namespace
{

std::string
Key(unsigned tree, unsigned view, unsigned draw)
{
  char text[64];
  std::snprintf(text, sizeof(text), "tree-%03u_view-%03u_image-%02u", tree, view, draw);
  return text;
}

} // namespace

FinishedDataset::FinishedDataset(const std::filesystem::path & directory)
  : m_Directory(directory)
{
  const std::string name = directory.string();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
  {
    throw InputError(name, "", "no such dataset folder");
  }
  for (const char * file : { "index.csv", "manifest.json", "views.json" })
  {
    if (!std::filesystem::is_regular_file(directory / file, error))
    {
      throw InputError(name,
                       file,
                       "missing: the dataset is not finished (vdrr-dataset writes it once every item is; "
                       "vdrr-dataset MANIFEST -o DIR --merge says what is left)");
    }
  }
  m_Manifest = ReadDatasetManifest((directory / "manifest.json").string());
  m_Geometry = DatasetViews(m_Manifest);
  std::string first;
  if (const std::size_t missing = MissingDatasetItems(m_Manifest, m_Geometry, directory, 1, &first))
  {
    throw InputError(name, first, "the item is not finished (no done marker matching manifest.json)");
  }
  for (unsigned t = 0; t < m_Manifest.trees; ++t)
  {
    for (unsigned v = 0; v < m_Geometry.NumberOfViews(); ++v)
    {
      for (unsigned n = 0; n < m_Manifest.noiseDraws; ++n)
      {
        DatasetImageEntry e;
        e.tree = t;
        e.view = v;
        e.draw = n;
        e.noiseSeed = DatasetNoiseSeed(m_Manifest, t, v, n);
        e.key = Key(t, v, n);
        e.image = DatasetImagePath(t, v, n);
        e.folder = std::filesystem::path(e.image).parent_path().string();
        m_Images.push_back(std::move(e));
      }
    }
  }
  if (HasLabels())
  {
    std::set<std::string> categories;
    for (unsigned t = 0; t < m_Manifest.trees; ++t)
    {
      for (const auto & [cylinder, category] : TreeCategories(t))
      {
        categories.insert(category);
      }
    }
    m_Categories.assign(categories.begin(), categories.end());
    m_Categories.push_back("device");
  }
}

std::map<std::string, std::string>
FinishedDataset::TreeCategories(unsigned tree) const
{
  char folder[32];
  std::snprintf(folder, sizeof(folder), "tree-%03u", tree);
  std::map<std::string, std::string> categories;
  const std::filesystem::path topology = m_Directory / folder / "topology.json";
  std::error_code error;
  if (std::filesystem::is_regular_file(topology, error))
  {
    const nlohmann::json t = ReadJsonFile(topology.string());
    for (const auto & segment : t.at("segments"))
    {
      categories[segment.at("name").get<std::string>()] = segment.at("vessel").get<std::string>();
    }
  }
  // Cylinders the topology does not name (a tree file's, a device's) are categories of their own.
  char view[32];
  std::snprintf(view, sizeof(view), "view-%03u", 0u);
  const nlohmann::json c = ReadJsonFile((m_Directory / folder / view / "centrelines.json").string());
  for (const auto & segment : c.at("segments"))
  {
    const std::string name = segment.at("name").get<std::string>();
    categories.emplace(name, name);
  }
  return categories;
}

std::vector<int>
FinishedDataset::LabelCategories(unsigned tree, unsigned view) const
{
  char folder[64];
  std::snprintf(folder, sizeof(folder), "tree-%03u/view-%03u", tree, view);
  const std::filesystem::path file = m_Directory / folder / "centrelines.json";
  const nlohmann::json c = ReadJsonFile(file.string());
  const std::map<std::string, std::string> names = TreeCategories(tree);
  std::vector<int> categories;
  for (const auto & segment : c.at("segments"))
  {
    const int label = segment.at("label").get<int>();
    if (label < 1 || label > 65535)
    {
      throw InputError(
        file.string(), "segments[].label", "expected a label in [1, 65535], got " + std::to_string(label));
    }
    if (categories.size() < static_cast<std::size_t>(label))
    {
      categories.resize(label, -1);
    }
    const std::string & category = names.at(segment.at("name").get<std::string>());
    categories[label - 1] =
      static_cast<int>(std::lower_bound(m_Categories.begin(), m_Categories.end() - 1, category) - m_Categories.begin());
  }
  return categories;
}

} // namespace vdrr
