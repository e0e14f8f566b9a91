#include "vdrrDatasetTree.h"

#include "vdrrInputError.h"
#include "vdrrVesselFormats.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace vdrr
{

std::uint32_t
DatasetNoiseSeed(const DatasetManifest & manifest, std::size_t tree, std::size_t view, std::size_t draw)
{
  // Distinct for every image of a dataset up to 1000 views and 1000 draws per tree.
  return static_cast<std::uint32_t>(manifest.imaging.seed + 1000000ull * tree + 1000ull * view + draw);
}

DatasetTree::DatasetTree(const DatasetManifest & manifest,
                         const ProjectionGeometry & geometry,
                         unsigned tree,
                         const std::string & generatedTreeName,
                         const std::vector<unsigned> & views)
  : m_Manifest(manifest)
  , m_Index(tree)
  , m_Source(manifest.treeFiles.empty() ? ToString(manifest.preset) : manifest.treeFiles.at(tree))
  , m_Settings(ItemImaging(manifest, tree, views.empty() ? 0 : views.front()))
{
  if (manifest.imagingPerView && views.size() != 1)
  {
    throw std::invalid_argument("DatasetTree: a manifest that draws its imaging per view renders one view at a time");
  }
  if (manifest.treeFiles.empty())
  {
    m_Seed = manifest.firstSeed + tree;
    TreeGeneratorOptions options;
    options.preset = manifest.preset;
    options.seed = m_Seed;
    options.lesionCount = manifest.lesionsPerTree;
    m_Generated = GenerateTree(options);
    m_Scene = m_Generated->scene;
  }
  else
  {
    m_Scene = ReadVesselFile(ResolveManifestPath(manifest, manifest.treeFiles[tree]).string()).scene;
  }
  ProjectionGeometry rendered;
  for (unsigned v = 0; v < geometry.NumberOfViews(); ++v)
  {
    if (views.empty() || std::binary_search(views.begin(), views.end(), v))
    {
      rendered.AddView(geometry.View(v));
      m_Views.push_back(v);
    }
  }
  if (m_Views.size() != (views.empty() ? geometry.NumberOfViews() : views.size()))
  {
    throw std::invalid_argument("DatasetTree: views must be ascending indices into the dataset's views");
  }
  m_Pipeline.emplace(m_Settings, rendered);
  std::optional<AngiogramFrameScene> compiled;
  try
  {
    compiled.emplace(m_Pipeline->FilledVessels(m_Scene));
  }
  catch (const std::invalid_argument & e)
  {
    // A tree that cannot be built (a bend too tight for its radius), named as the user gave it.
    throw InputError(manifest.treeFiles.empty() ? generatedTreeName
                                                : ResolveManifestPath(manifest, manifest.treeFiles[tree]).string(),
                     "",
                     e.what());
  }
  m_Frame = m_Pipeline->RenderFrame(*compiled);
}

unsigned
DatasetTree::FrameIndex(unsigned view) const
{
  const auto found = std::lower_bound(m_Views.begin(), m_Views.end(), view);
  if (found == m_Views.end() || *found != view)
  {
    throw std::out_of_range("DatasetTree: view " + std::to_string(view) + " was not rendered for tree " +
                            std::to_string(m_Index));
  }
  return static_cast<unsigned>(found - m_Views.begin());
}

AngiogramRenderer::ExposedView
DatasetTree::Expose(unsigned view) const
{
  return m_Pipeline->Expose(m_Frame, FrameIndex(view));
}

AngiogramRenderer::DisplayedView
DatasetTree::Display(const AngiogramRenderer::ExposedView & exposed, unsigned view, unsigned draw) const
{
  return m_Pipeline->Display(exposed, DatasetNoiseSeed(m_Manifest, m_Index, view, draw));
}

} // namespace vdrr
