#ifndef vdrrDataset_h
#define vdrrDataset_h

#include "vdrrAngiogramOptions.h"
#include "vdrrDatasetWork.h"
#include "vdrrTreeGenerator.h"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vdrr
{

/** Views drawn at random, C-arm style, the same for every tree of a dataset. */
struct RandomViews
{
  unsigned count = 10;
  std::uint64_t seed = 1;
  std::array<double, 2> primaryDeg { { -45, 60 } };   ///< RAO < 0 < LAO
  std::array<double, 2> secondaryDeg { { -35, 35 } }; ///< caudal < 0 < cranial
  std::array<double, 2> sid { { 950, 1200 } };
  std::array<double, 2> sod { { 700, 800 } };
  DetectorSpec detector { { { 512, 512 } }, Eigen::Vector2d(0.308, 0.308) };
};

/** A dataset manifest (`vdrr-dataset MANIFEST`): trees × views × noise draws. */
struct DatasetManifest
{
  std::string file; ///< where it was read from, for messages and relative paths
  // Trees: generated (preset, count, first seed) or given as files.
  TreePreset preset = TreePreset::Lca;
  unsigned trees = 10;
  std::uint64_t firstSeed = 1;
  unsigned lesionsPerTree = 0; ///< lesions drawn by rule on every generated tree (vdrr::DrawLesions)
  std::vector<std::string> treeFiles;
  // Views: drawn, or a views file.
  std::optional<RandomViews> randomViews;
  std::string viewsFile;
  unsigned noiseDraws = 10;
  AngiogramSettings imaging;
  bool anatomyPerTree = true; ///< each tree gets its own patient (anatomy seed = tree seed)
  /** Imaging settings drawn per tree (domain randomisation): a settings key of a real-valued row
   * (`detector.quanta`) and the interval its value is drawn from, uniformly, inside the row's range.
   * In the manifest's order (keys sorted); empty: every tree takes `imaging` as it is. */
  std::vector<std::pair<std::string, std::array<double, 2>>> imagingRanges;
  /** `imaging_ranges_per`: false ("tree", the default), every view of a tree shares one draw, as
   * one system with one protocol would image a patient; true ("view"), each view draws its own,
   * as the exposure control re-chooses kVp and dose at each angulation and archives mix systems.
   * Per view, a dataset's images are as many independent draws as it has items, not as it has
   * trees; each view is then rendered on its own (the tree is built once per view). */
  bool imagingPerView = false;
};

/** Item (tree, view)'s imaging settings: the manifest's `imaging`, the tree's own anatomy seed when
 * anatomyPerTree, and the draws from imagingRanges, seeded by the tree's seed (and with
 * imagingPerView by the view's index too), so that an item's settings depend neither on how many
 * trees nor on how many views the manifest has. Without imagingPerView, `view` is not used. */
AngiogramSettings ItemImaging(const DatasetManifest & manifest, unsigned tree, unsigned view);

/** Read and check a manifest; every problem is a vdrr::InputError naming the file and JSON path. */
DatasetManifest ReadDatasetManifest(const std::string & file);

/** Where RunDataset writes image `draw` of tree `tree` in view `view`, relative to the dataset's
 * folder, as index.csv lists it: `tree-000/view-001/image-02.png`. */
std::string DatasetImagePath(std::size_t tree, std::size_t view, std::size_t draw);
/** A tree's folder, relative to the dataset's: `tree-000` (its scene and topology). */
std::string DatasetTreeFolder(std::size_t tree);
/** An item's folder, relative to the dataset's: `tree-000/view-001` (its images, labels, marker). */
std::string DatasetItemFolder(std::size_t tree, std::size_t view);

/** A path the manifest gives (a tree or views file), relative to the manifest's folder unless absolute. */
std::filesystem::path ResolveManifestPath(const DatasetManifest & manifest, const std::string & path);

/** The views of a manifest (drawn deterministically from its seed, or read from its file). */
ProjectionGeometry DatasetViews(const DatasetManifest & manifest);

/** What a dataset run did. */
struct DatasetSummary
{
  std::size_t images = 0;   ///< images of the items this run was given (all of them, without a batch source)
  std::size_t rendered = 0; ///< images rendered by this run
  std::size_t skipped = 0;  ///< images found finished and kept
  /** Items (tree views) of the whole dataset that were not finished, by this run or any other, when
   * it ended; 0 means the dataset is complete and its index was written. Counted only when the run
   * finishes the dataset (DatasetRunOptions::finish). */
  std::size_t missingItems = 0;
  bool indexed = false; ///< index.csv, views.json and manifest.json were written
};

/** Progress of a dataset run: items (tree × view) done of those it was given, images done. */
using DatasetProgress = std::function<void(std::size_t itemsDone, std::size_t items, std::size_t imagesDone)>;

/** How a run takes its share of a dataset. */
struct DatasetRunOptions
{
  DatasetProgress progress;
  /** The batches to render (DatasetWork: a shard's share, or an MPI rank's requests); empty: every
   * item of the dataset. */
  DatasetBatchSource batches;
  /** Items the batches hold, for progress (0: every item of the dataset). */
  std::size_t items = 0;
  /** At the end, write the index if every item of the dataset is finished (FinishDataset). */
  bool finish = true;
  /** Batches rendered at once in this process, each by its own thread with its share of the
   * manifest's work units (at least one). One item's chain has serial steps (the display, the
   * labels, the PNG writing), so on a few cores two items at a time keep both busy where one item
   * with both cores does not; the images are the same bytes either way. 0 or 1: one batch at a time
   * with every work unit. Without `batches`, a dataset of few trees is cut into runs of views so
   * that every worker has some (DatasetBatchViews), and there are never more workers than batches. */
  unsigned workers = 1;
};

/** Render the dataset into `directory`: `tree-TTT/tree.scene.json` (and `topology.json` for a
 * generated tree), `tree-TTT/view-VVV/image-NN.png` for every noise draw with the view's labels
 * beside them (`mask.png`, `labels.png`, `depth.mha`, `centrelines.json`, `iodine.mha`), and, once
 * every item is finished, `index.csv` listing every image with its tree, view, noise seed and
 * imaging parameters, plus `views.json` and `manifest.json` (the manifest as run). Resumable: an
 * item (a tree's view) is kept when its `done` marker records the tree, view, noise seeds and
 * imaging settings the manifest asks for now, and made again otherwise (a changed manifest redoes
 * what it changed). An interrupted item has no marker: its files are written under hidden temporary
 * names (StagedOutputs), which a run killed by a signal may leave behind and the next run removes
 * before redoing the item. Runs given disjoint batches (shards, MPI ranks) may share `directory`:
 * each item's folder is written by one run, a tree's shared files are written whole under temporary
 * names and renamed, and the index is written by whichever run finds the dataset complete. Noise
 * seeds are seed + 10^6·tree + 1000·view + draw (32 bits), distinct for up to 4000 trees and 1000
 * views. */
DatasetSummary RunDataset(const DatasetManifest & manifest,
                          const std::filesystem::path & directory,
                          const DatasetRunOptions & options = {});

/** Items of the dataset in `directory` that are not finished (no `done` marker recording what the
 * manifest asks for now), counting up to `limit` of them, tree by tree; the first is stored in
 * `first` when given. */
std::size_t MissingDatasetItems(const DatasetManifest & manifest,
                                const ProjectionGeometry & geometry,
                                const std::filesystem::path & directory,
                                std::size_t limit = SIZE_MAX,
                                std::string * first = nullptr);

/** Write `index.csv`, `views.json` and `manifest.json` of a dataset whose every item is finished;
 * returns the number of unfinished items (up to `limit`) and writes nothing when there are any. */
std::size_t FinishDataset(const DatasetManifest & manifest,
                          const std::filesystem::path & directory,
                          std::size_t limit = SIZE_MAX);

} // namespace vdrr

#endif
