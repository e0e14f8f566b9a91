#ifndef vdrrDatasetTree_h
#define vdrrDatasetTree_h

#include "vdrrAngiogramSequenceRenderer.h"
#include "vdrrDataset.h"

#include <optional>
#include <string>
#include <vector>

namespace vdrr
{

/** The noise seed of image `draw` of tree `tree` in view `view`: seed + 10^6·tree + 1000·view + draw
 * (32 bits), distinct for up to 4000 trees and 1000 views; it depends on the item alone, so any
 * split of a dataset over processes or data-loader workers draws the same noise. */
std::uint32_t DatasetNoiseSeed(const DatasetManifest & manifest, std::size_t tree, std::size_t view, std::size_t draw);

/** \class DatasetTree
 * \brief One tree of a dataset manifest rendered through every view of the dataset: what
 * vdrr-dataset writes for the tree and what the Python iterator yields, from one implementation.
 *
 * Making it builds the tree (generated from the manifest's preset and the tree's seed, or read from
 * its file), its imaging settings (ItemImaging) and the angiogram pipeline (which projects the
 * tree's own anatomy), fills the tree with contrast and renders the frame through every view; each
 * image is then that frame displayed with its own noise (Display). Given `views` (indices into
 * `geometry`, ascending), only those views are rendered, and each comes out exactly as it does in a
 * render of all views (every view's image and labels depend on the tree and that view alone): this
 * is how a shard or an MPI rank renders its share of a tree. A manifest that draws its imaging per
 * view (DatasetManifest::imagingPerView) gives each view its own settings, so its trees are made
 * for one view each (`views` of one index; std::invalid_argument otherwise). Throws
 * vdrr::InputError naming the tree's file (or `generatedTreeName` for a generated tree) when the
 * tree cannot be built. */
class DatasetTree
{
public:
  DatasetTree(const DatasetManifest & manifest,
              const ProjectionGeometry & geometry,
              unsigned tree,
              const std::string & generatedTreeName = "",
              const std::vector<unsigned> & views = {});

  unsigned Index() const { return m_Index; }
  /** The generator's seed (manifest first_seed + tree); 0 for a tree read from a file. */
  std::uint64_t Seed() const { return m_Seed; }
  /** The preset's name, or the tree's file as the manifest gives it. */
  const std::string & Source() const { return m_Source; }
  const AngiogramSettings & Settings() const { return m_Settings; }
  const Scene & TreeScene() const { return m_Scene; }
  /** The generated tree with its topology; none for a tree read from a file. */
  const std::optional<GeneratedTree> & Generated() const { return m_Generated; }
  /** The frame through the rendered views, in their order: iodine, transmission and, with labels,
   * each view's labels; FrameIndex gives a view's place in it. */
  const AngiogramSequenceFrame & Frame() const { return m_Frame; }
  /** Where view `view` (an index into the dataset's geometry) lies in Frame(); throws
   * std::out_of_range for a view this tree was not rendered through. */
  unsigned FrameIndex(unsigned view) const;
  /** What the draws of view `view` (an index into the dataset's geometry) share
   * (AngiogramRenderer::Expose), and image `draw` of it: the frame through the detector with
   * DatasetNoiseSeed's noise. */
  AngiogramRenderer::ExposedView Expose(unsigned view) const;
  AngiogramRenderer::DisplayedView Display(const AngiogramRenderer::ExposedView & exposed,
                                           unsigned view,
                                           unsigned draw) const;

private:
  const DatasetManifest & m_Manifest;
  unsigned m_Index;
  std::uint64_t m_Seed = 0;
  std::string m_Source;
  AngiogramSettings m_Settings;
  Scene m_Scene;
  std::optional<GeneratedTree> m_Generated;
  std::vector<unsigned> m_Views; ///< the rendered views, as indices into the dataset's geometry
  std::optional<AngiogramSequenceRenderer> m_Pipeline;
  AngiogramSequenceFrame m_Frame;
};

} // namespace vdrr

#endif
