#include "vdrrDataset.h"

#include "vdrrAngiogramRevision.h"

#include "vdrrDatasetTree.h"

#include "vdrrAngiogramOutputs.h"
#include "vdrrAngiogramSequenceRenderer.h"
#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrJsonDiagnostics.h"
#include "vdrrJsonObjectReader.h"
#include "vdrrJsonParser.h"
#include "vdrrJsonWriter.h"
#include "vdrrPortableRandom.h"
#include "vdrrSceneJson.h"
#include "vdrrVesselFormats.h"
#include "vdrrViewsJson.h"

#include "itkMultiThreaderBase.h"
#include "itkObjectFactoryBase.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iterator>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace vdrr
{

namespace
{

std::string
Numbered(const char * stem, std::size_t n, int width = 3)
{
  char text[64];
  std::snprintf(text, sizeof(text), "%s-%0*zu", stem, width, n);
  return text;
}

/** What an item (a tree's view) was made from: a `done` marker holding anything else is stale, and
 * the item is made again. */
std::string
ItemFingerprint(const DatasetManifest & m,
                const std::string & treeSource,
                std::uint64_t treeSeed,
                const AngiogramSettings & settings,
                const ProjectionView & view,
                std::size_t tree,
                std::size_t v)
{
  nlohmann::json j;
  j["renderer_revision"] = AngiogramRendererRevision;
  j["tree"] = { { "source", treeSource }, { "seed", treeSeed } };
  ProjectionGeometry one;
  one.AddView(view);
  j["view"] = ViewsToJson(one);
  j["noise_draws"] = m.noiseDraws;
  j["first_noise_seed"] = DatasetNoiseSeed(m, tree, v, 0);
  j["imaging"] = AngiogramSettingsToJson(settings);
  return j.dump() + "\n";
}

/** Hidden temporaries a killed run left in a directory (StagedOutputs names them `.tmp-*`). */
void
RemoveTemporaries(const std::filesystem::path & directory)
{
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
  {
    return;
  }
  for (const auto & entry : std::filesystem::directory_iterator(directory, error))
  {
    if (entry.path().filename().string().rfind(".tmp-", 0) == 0)
    {
      std::filesystem::remove(entry.path(), error);
    }
  }
}

std::string
ReadSmallFile(const std::filesystem::path & file)
{
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

} // namespace

std::string
DatasetTreeFolder(std::size_t tree)
{
  return Numbered("tree", tree);
}

std::string
DatasetItemFolder(std::size_t tree, std::size_t view)
{
  return DatasetTreeFolder(tree) + "/" + Numbered("view", view);
}

std::string
DatasetImagePath(std::size_t tree, std::size_t view, std::size_t draw)
{
  return DatasetItemFolder(tree, view) + "/" + Numbered("image", draw, 2) + ".png";
}

std::filesystem::path
ResolveManifestPath(const DatasetManifest & manifest, const std::string & path)
{
  const std::filesystem::path p(path);
  return p.is_absolute() ? p : std::filesystem::path(manifest.file).parent_path() / p;
}

DatasetManifest
ReadDatasetManifest(const std::string & file)
{
  const nlohmann::json document = ReadJsonFile(file);
  DatasetManifest m;
  m.file = file;
  const ValueRange drawsRange = ValueRange::Closed(1, 1000).Integers();
  // Noise seeds are seed + 10^6·tree + 1000·view + draw in 32 bits: distinct up to 4294 trees.
  const ValueRange treesRange = ValueRange::Closed(1, 4000).Integers();
  const ValueRange viewsRange = ValueRange::Closed(1, 1000).Integers();
  const ValueRange seedRange = ValueRange::Closed(0, 1.8e19).Integers();
  const ValueRange primaryRange = ValueRange::Closed(-180, 180);
  const ValueRange secondaryRange = ValueRange::Closed(-90, 90);
  const ValueRange distanceRange = ValueRange::Closed(1, 1e5);
  const ValueRange pixelsRange = ValueRange::Closed(1, 16384);
  const ValueRange spacingRange = ValueRange::Closed(1e-3, 100);
  JsonObjectReader r(document, file, "");
  std::string format = "vesseldrr-dataset/1";
  r.String("format", format);
  if (format != "vesseldrr-dataset/1")
  {
    throw InputError(file, "format", "expected \"vesseldrr-dataset/1\", got " + JsonQuoted(format));
  }
  r.Count("noise_draws", m.noiseDraws, drawsRange, drawsRange.Describe("a number of noise draws"));
  r.Boolean("anatomy_per_tree", m.anatomyPerTree);
  if (!r.Has("trees"))
  {
    throw InputError(file, "trees", "missing: give {\"preset\", \"count\", \"first_seed\"} or {\"files\": [...]}");
  }
  r.Object("trees",
           [&](JsonObjectReader & t)
           {
             std::string preset = ToString(m.preset);
             t.String("preset", preset);
             try
             {
               m.preset = ParseTreePreset(preset);
             }
             catch (const std::invalid_argument & e)
             {
               throw InputError(file, "trees.preset", e.what());
             }
             t.Count("count", m.trees, treesRange, treesRange.Describe("a number of trees"));
             t.Count("first_seed", m.firstSeed, seedRange, seedRange.Describe("a seed"));
             const ValueRange lesionsRange = ValueRange::Closed(0, 20).Integers();
             t.Count("lesions", m.lesionsPerTree, lesionsRange, lesionsRange.Describe("a number of lesions"));
             t.Strings("files", m.treeFiles);
             if (t.Has("files") && (t.Has("preset") || t.Has("count") || t.Has("first_seed") || t.Has("lesions")))
             {
               throw InputError(file, "trees.files", "give either files or preset/count/first_seed/lesions, not both");
             }
           });
  if (!m.treeFiles.empty())
  {
    if (m.treeFiles.size() > 4000)
    {
      throw InputError(file, "trees.files", "expected at most 4000 trees, got " + std::to_string(m.treeFiles.size()));
    }
    m.trees = static_cast<unsigned>(m.treeFiles.size());
    for (std::size_t i = 0; i < m.treeFiles.size(); ++i)
    {
      std::error_code error;
      if (!std::filesystem::is_regular_file(ResolveManifestPath(m, m.treeFiles[i]), error))
      {
        throw InputError(file, JsonElement("trees.files", i), "no such file: " + JsonQuoted(m.treeFiles[i]));
      }
    }
  }
  if (!r.Has("views"))
  {
    throw InputError(file, "views", "missing: give {\"file\": \"x.views.json\"} or {\"random\": {...}}");
  }
  r.Object(
    "views",
    [&](JsonObjectReader & v)
    {
      v.String("file", m.viewsFile);
      if (v.Has("random"))
      {
        RandomViews random;
        v.Object(
          "random",
          [&](JsonObjectReader & x)
          {
            x.Count("count", random.count, viewsRange, viewsRange.Describe("a number of views"));
            x.Count("seed", random.seed, seedRange, seedRange.Describe("a seed"));
            x.Pair("primary_deg", random.primaryDeg, primaryRange, "[min, max] degrees within [-180, 180]");
            x.Pair("secondary_deg", random.secondaryDeg, secondaryRange, "[min, max] degrees within [-90, 90]");
            x.Pair("sid", random.sid, distanceRange, "[min, max] mm");
            x.Pair("sod", random.sod, distanceRange, "[min, max] mm");
            x.Object(
              "detector",
              [&](JsonObjectReader & d)
              {
                std::array<double, 2> size { { double(random.detector.size[0]), double(random.detector.size[1]) } };
                std::array<double, 2> spacing { { random.detector.spacing.x(), random.detector.spacing.y() } };
                d.Two("size", size, pixelsRange, "[columns, rows], each in [1, 16384]");
                d.Two("spacing", spacing, spacingRange, "[u, v] mm, each in [0.001, 100]");
                if (size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]))
                {
                  throw InputError(file, "views.random.detector.size", "expected whole numbers of pixels");
                }
                random.detector.size = { static_cast<unsigned>(size[0]), static_cast<unsigned>(size[1]) };
                random.detector.spacing = Eigen::Vector2d(spacing[0], spacing[1]);
              });
          });
        if (!(random.sod[1] < random.sid[0]))
        {
          std::ostringstream s;
          s << "the isocentre must lie between source and detector: every sod (up to " << random.sod[1]
            << " mm) must be below every sid (from " << random.sid[0] << " mm)";
          throw InputError(file, "views.random.sod", s.str());
        }
        m.randomViews = random;
      }
      if (m.viewsFile.empty() == !m.randomViews)
      {
        throw InputError(file, "views", "give exactly one of \"file\" and \"random\"");
      }
    });
  if (r.Has("imaging"))
  {
    m.imaging = ParseAngiogramSettings(document["imaging"], file, "imaging");
  }
  r.Known("imaging");
  if (r.Has("imaging_ranges"))
  {
    const nlohmann::json & ranges = document["imaging_ranges"];
    if (!ranges.is_object())
    {
      throw InputError(
        file, "imaging_ranges", "expected an object of settings keys and [min, max], got " + ShownJsonValue(&ranges));
    }
    JsonObjectReader inner(ranges, file, "imaging_ranges");
    for (auto it = ranges.begin(); it != ranges.end(); ++it)
    {
      const std::string field = JsonMember("imaging_ranges", it.key());
      const AngiogramSettingsKey * row = nullptr;
      try
      {
        row = &FindAngiogramSetting(it.key());
      }
      catch (const std::out_of_range &)
      {
        throw InputError(file, field, "not a settings key (Documentation/Formats.md, settings.json)");
      }
      if (row->IsBoolean() || row->IsInteger())
      {
        throw InputError(file, field, "only real-valued settings are drawn; this one is a flag or a whole number");
      }
      std::array<double, 2> range {};
      inner.Pair(it.key().c_str(), range, row->range, "[min, max] with min <= max, each " + row->Expected());
      m.imagingRanges.emplace_back(it.key(), range);
    }
    inner.Finish();
  }
  r.Known("imaging_ranges");
  if (r.Has("imaging_ranges_per"))
  {
    const nlohmann::json & per = document["imaging_ranges_per"];
    if (!per.is_string() || (per != "tree" && per != "view"))
    {
      throw InputError(file, "imaging_ranges_per", "expected \"tree\" or \"view\", got " + ShownJsonValue(&per));
    }
    m.imagingPerView = per == "view";
  }
  r.Known("imaging_ranges_per");
  r.Finish();
  if (m.imaging.sequence.frames != 0)
  {
    throw InputError(file, "imaging.sequence.frames", "a dataset renders still frames: expected 0");
  }
  // Refuse absurd requests before any work.
  const ProjectionGeometry views = DatasetViews(m);
  if (views.NumberOfViews() > 1000)
  {
    throw InputError(file, "views", "expected at most 1000 views, got " + std::to_string(views.NumberOfViews()));
  }
  // Every item's draws must make settings that hold together (a white level above the black one):
  // checked now, so that a run never stops half way.
  const unsigned drawsPerTree = m.imagingPerView ? static_cast<unsigned>(views.NumberOfViews()) : 1;
  for (unsigned t = 0; t < m.trees && !m.imagingRanges.empty(); ++t)
  {
    for (unsigned v = 0; v < drawsPerTree; ++v)
    {
      const AngiogramSettings drawn = ItemImaging(m, t, v);
      try
      {
        drawn.imaging.Validate();
      }
      catch (const InputError & e)
      {
        const std::string item = "tree " + std::to_string(t) + (m.imagingPerView ? " view " + std::to_string(v) : "");
        throw InputError(file, "imaging_ranges", item + " draws " + e.Field() + ": " + e.Problem());
      }
    }
  }
  const auto & detector = views.Detector();
  const double pixels = double(detector.size[0]) * detector.size[1] * views.NumberOfViews() * m.trees * m.noiseDraws;
  if (pixels > 1e11)
  {
    std::ostringstream s;
    s << "the dataset would hold " << pixels << " pixels, more than 1e11; make fewer trees, views or draws";
    throw InputError(file, "trees", s.str());
  }
  return m;
}

AngiogramSettings
ItemImaging(const DatasetManifest & m, unsigned tree, unsigned view)
{
  AngiogramSettings settings = m.imaging;
  const std::uint64_t treeSeed = m.firstSeed + tree;
  if (m.anatomyPerTree)
  {
    settings.imaging.thorax.seed = m.treeFiles.empty() ? treeSeed : tree + 1;
  }
  // Its own stream: the draws change neither the tree nor its views. Per view, each view's stream
  // is the tree's moved by a multiple of the golden-ratio constant (PortableRandom mixes its seed).
  std::uint64_t stream = (m.treeFiles.empty() ? treeSeed : tree + 1) ^ 0x696d6167696e67ull;
  if (m.imagingPerView)
  {
    stream += 0x9e3779b97f4a7c15ull * (std::uint64_t { view } + 1);
  }
  PortableRandom random(stream);
  for (const auto & [key, range] : m.imagingRanges)
  {
    const double value = random.Uniform(range[0], range[1]);
    std::get<double & (*)(AngiogramSettings &)>(FindAngiogramSetting(key).field)(settings) = value;
  }
  return settings;
}

ProjectionGeometry
DatasetViews(const DatasetManifest & m)
{
  if (!m.viewsFile.empty())
  {
    return ReadViewsFile(ResolveManifestPath(m, m.viewsFile).string());
  }
  const RandomViews & r = *m.randomViews;
  PortableRandom random(r.seed);
  const auto draw = [&](const std::array<double, 2> & range) { return random.Uniform(range[0], range[1]); };
  ProjectionGeometry geometry;
  for (unsigned v = 0; v < r.count; ++v)
  {
    CArmAngles angles;
    angles.primaryDeg = draw(r.primaryDeg);
    angles.secondaryDeg = draw(r.secondaryDeg);
    angles.sid = draw(r.sid);
    angles.sod = draw(r.sod);
    geometry.AddView(ProjectionView::FromCArm(CArmViewName(angles), angles, r.detector));
  }
  geometry.Validate();
  return geometry;
}

namespace
{

std::string
TreeSource(const DatasetManifest & m, unsigned t)
{
  return m.treeFiles.empty() ? ToString(m.preset) : m.treeFiles[t];
}

std::filesystem::path
TreeDirectory(const std::filesystem::path & directory, unsigned t)
{
  return directory / DatasetTreeFolder(t);
}

std::filesystem::path
ViewDirectory(const std::filesystem::path & directory, unsigned t, unsigned v)
{
  return directory / DatasetItemFolder(t, v);
}

/** Whether item (t, v) is finished: its marker records what the manifest asks for now. */
bool
ItemDone(const DatasetManifest & m,
         const ProjectionGeometry & geometry,
         const std::filesystem::path & directory,
         unsigned t,
         unsigned v,
         const AngiogramSettings & settings)
{
  const std::filesystem::path marker = ViewDirectory(directory, t, v) / "done";
  std::error_code error;
  return std::filesystem::exists(marker, error) &&
         ReadSmallFile(marker) ==
           ItemFingerprint(m, TreeSource(m, t), m.firstSeed + t, settings, geometry.View(v), t, v);
}

/** index.csv: every image of the dataset, whoever rendered it. */
std::string
IndexText(const DatasetManifest & m, const ProjectionGeometry & geometry)
{
  const unsigned views = static_cast<unsigned>(geometry.NumberOfViews());
  std::ostringstream index;
  index
    << "image,tree,tree_seed,tree_source,view,view_name,primary_deg,secondary_deg,sid_mm,sod_mm,noise_draw,noise_seed,"
       "kvp,energy_kev,concentration_mg_per_ml,detector_quanta,scatter_fraction,anatomy_seed,mask,labels,depth,"
       "centrelines,segments\n";
  for (unsigned t = 0; t < m.trees; ++t)
  {
    const std::uint64_t treeSeed = m.firstSeed + t;
    const std::string source = TreeSource(m, t);
    for (unsigned v = 0; v < views; ++v)
    {
      const AngiogramSettings settings = ItemImaging(m, t, v);
      const auto & carm = geometry.View(v).CArm();
      const auto angle = [&](double CArmAngles::*member)
      {
        std::ostringstream text;
        if (carm)
        {
          text << (*carm).*member;
        }
        return text.str();
      };
      for (unsigned n = 0; n < m.noiseDraws; ++n)
      {
        const std::string rel = DatasetItemFolder(t, v) + "/";
        index << DatasetImagePath(t, v, n) << ',' << t << ',' << (m.treeFiles.empty() ? std::to_string(treeSeed) : "")
              << ',' << source << ',' << v << ',' << geometry.View(v).Name() << ',' << angle(&CArmAngles::primaryDeg)
              << ',' << angle(&CArmAngles::secondaryDeg) << ',' << angle(&CArmAngles::sid) << ','
              << angle(&CArmAngles::sod) << ',' << n << ',' << DatasetNoiseSeed(m, t, v, n) << ','
              << settings.imaging.kVp << ',' << settings.imaging.energyKeV << ',' << settings.concentration << ','
              << settings.imaging.detectorQuanta << ',' << settings.imaging.detector.scatterFraction << ','
              << (settings.imaging.anatomy ? std::to_string(settings.imaging.thorax.seed) : "");
        if (settings.labels)
        {
          index << ',' << rel << "mask.png," << rel << "labels.png," << rel << "depth.mha," << rel
                << "centrelines.json," << rel << "segments.png\n";
        }
        else
        {
          index << ",,,,,\n";
        }
      }
    }
  }
  return index.str();
}

/** manifest.json: the manifest as run, its trees and views resolved. */
std::string
RunManifestText(const DatasetManifest & m)
{
  nlohmann::ordered_json run;
  run["format"] = "vesseldrr-dataset/1";
  run["trees"] =
    m.treeFiles.empty()
      ? nlohmann::ordered_json { { "preset", ToString(m.preset) },
                                 { "count", m.trees },
                                 { "first_seed", m.firstSeed },
                                 { "lesions", m.lesionsPerTree } }
      : nlohmann::ordered_json { { "files",
                                   [&]
                                   {
                                     std::vector<std::string> files;
                                     for (const auto & f : m.treeFiles)
                                     {
                                       files.push_back(std::filesystem::absolute(ResolveManifestPath(m, f)).string());
                                     }
                                     return files;
                                   }() } };
  run["views"] = { { "file", "views.json" } };
  run["noise_draws"] = m.noiseDraws;
  run["anatomy_per_tree"] = m.anatomyPerTree;
  run["imaging"] = AngiogramSettingsToJson(m.imaging);
  if (!m.imagingRanges.empty())
  {
    nlohmann::ordered_json ranges = nlohmann::ordered_json::object();
    for (const auto & [key, range] : m.imagingRanges)
    {
      ranges[key] = { range[0], range[1] };
    }
    run["imaging_ranges"] = ranges;
    if (m.imagingPerView)
    {
      run["imaging_ranges_per"] = "view";
    }
  }
  return JsonText(run);
}

/** Render the items `todo` of tree `t` through one DatasetTree (the views of one imaging draw),
 * calling itemDone() after each is committed. */
void
RenderTreeItems(const DatasetManifest & m,
                const ProjectionGeometry & geometry,
                const std::filesystem::path & directory,
                unsigned t,
                const std::vector<unsigned> & todo,
                const std::function<void()> & itemDone)
{
  const std::filesystem::path treeDir = TreeDirectory(directory, t);
  std::filesystem::create_directories(treeDir);
  // The tree, rendered through the views to do (DatasetTree); a generated one is written with its
  // topology by every run that renders it (the same bytes, renamed into place whole).
  const std::filesystem::path sceneFile = treeDir / "tree.scene.json";
  const DatasetTree tree(m, geometry, t, sceneFile.string(), todo);
  if (tree.Generated())
  {
    const std::string sceneText = SceneText(tree.TreeScene());
    std::error_code error;
    if (!std::filesystem::exists(sceneFile, error) || ReadSmallFile(sceneFile) != sceneText)
    {
      StagedOutputs treeFiles;
      treeFiles.StageText(sceneFile, sceneText);
      treeFiles.StageText(treeDir / "topology.json", JsonText(TopologyToJson(*tree.Generated())));
      treeFiles.Commit();
    }
  }
  const AngiogramSequenceFrame & frame = tree.Frame();
  const AngiogramSettings & settings = tree.Settings();
  for (const unsigned v : todo)
  {
    const unsigned local = tree.FrameIndex(v);
    const std::filesystem::path dir = ViewDirectory(directory, t, v);
    std::filesystem::create_directories(dir);
    RemoveTemporaries(dir);
    StagedOutputs outputs;
    const AngiogramRenderer::ExposedView exposed = tree.Expose(v);
    for (unsigned n = 0; n < m.noiseDraws; ++n)
    {
      StageDisplayedView(outputs, dir / (Numbered("image", n, 2) + ".png"), tree.Display(exposed, v, n));
    }
    AngiogramFileNames names;
    names.numberViews = false;
    if (settings.labels)
    {
      StageAngiogramViewLabels(outputs, dir, names, v, frame.labels[local], geometry.View(v));
    }
    const auto iodine = ExtractView<float>(frame.rendered.iodine.GetPointer(), local);
    outputs.Stage(dir / "iodine.mha", [&](const std::string & path) { WriteImage(iodine.GetPointer(), path); });
    outputs.Commit();
    // The marker last: an item without it is redone whole on the next run.
    WriteTextFileAtomically(dir / "done",
                            ItemFingerprint(m, TreeSource(m, t), m.firstSeed + t, settings, geometry.View(v), t, v));
    itemDone();
  }
}

/** Render the items `todo` of one batch: all through one DatasetTree, or with imagingPerView each
 * view through its own (its own settings). */
void
RenderBatch(const DatasetManifest & m,
            const ProjectionGeometry & geometry,
            const std::filesystem::path & directory,
            const DatasetBatch & batch,
            const std::vector<unsigned> & todo,
            const std::function<void()> & itemDone)
{
  if (!m.imagingPerView)
  {
    RenderTreeItems(m, geometry, directory, batch.tree, todo, itemDone);
    return;
  }
  for (const unsigned v : todo)
  {
    RenderTreeItems(m, geometry, directory, batch.tree, { v }, itemDone);
  }
}

} // namespace

std::size_t
MissingDatasetItems(const DatasetManifest & m,
                    const ProjectionGeometry & geometry,
                    const std::filesystem::path & directory,
                    std::size_t limit,
                    std::string * first)
{
  std::size_t missing = 0;
  const unsigned views = static_cast<unsigned>(geometry.NumberOfViews());
  for (unsigned t = 0; t < m.trees && missing < limit; ++t)
  {
    for (unsigned v = 0; v < views && missing < limit; ++v)
    {
      if (!ItemDone(m, geometry, directory, t, v, ItemImaging(m, t, v)))
      {
        if (missing++ == 0 && first)
        {
          *first = DatasetItemFolder(t, v);
        }
      }
    }
  }
  return missing;
}

std::size_t
FinishDataset(const DatasetManifest & m, const std::filesystem::path & directory, std::size_t limit)
{
  const ProjectionGeometry geometry = DatasetViews(m);
  const std::size_t missing = MissingDatasetItems(m, geometry, directory, limit);
  if (missing == 0)
  {
    // Every item is finished, so nothing writes into the trees' folders any more: what a killed run
    // left there (a tree's scene staged when it died) goes.
    for (unsigned t = 0; t < m.trees; ++t)
    {
      RemoveTemporaries(TreeDirectory(directory, t));
    }
    StagedOutputs finals;
    finals.StageText(directory / "index.csv", IndexText(m, geometry));
    finals.StageText(directory / "views.json", JsonText(ViewsToJson(geometry)));
    finals.StageText(directory / "manifest.json", RunManifestText(m));
    finals.Commit();
  }
  return missing;
}

DatasetSummary
RunDataset(const DatasetManifest & m, const std::filesystem::path & directory, const DatasetRunOptions & options)
{
  const ProjectionGeometry geometry = DatasetViews(m);
  const unsigned views = static_cast<unsigned>(geometry.NumberOfViews());
  std::filesystem::create_directories(directory);
  unsigned workers = std::max(1u, options.workers);
  DatasetBatchSource next = options.batches;
  if (!next)
  {
    // Every item: no more workers than batches, so that a small dataset keeps all the work units.
    std::vector<DatasetBatch> batches = DatasetBatches(m.trees, views, DatasetBatchViews(m.trees, views, workers));
    workers = static_cast<unsigned>(std::clamp<std::size_t>(batches.size(), 1, workers));
    next = BatchesInOrder(std::move(batches));
  }
  const std::size_t items = options.items ? options.items : std::size_t(m.trees) * views;

  // What the workers share: the batch source, the counts and the progress calls, under one lock.
  std::mutex lock;
  DatasetSummary summary;
  std::size_t itemsDone = 0;
  const auto report = [&]()
  {
    if (options.progress)
      options.progress(itemsDone, items, summary.rendered + summary.skipped);
  };
  std::exception_ptr failure;
  const auto work = [&](const DatasetManifest & manifest)
  {
    for (;;)
    {
      std::optional<DatasetBatch> batch;
      {
        const std::lock_guard<std::mutex> hold(lock);
        if (failure)
        {
          return;
        }
        batch = next();
      }
      if (!batch)
      {
        return;
      }
      std::vector<unsigned> todo;
      std::size_t kept = 0;
      for (const unsigned v : batch->views)
      {
        if (ItemDone(manifest, geometry, directory, batch->tree, v, ItemImaging(manifest, batch->tree, v)))
        {
          ++kept;
        }
        else
        {
          todo.push_back(v);
        }
      }
      {
        const std::lock_guard<std::mutex> hold(lock);
        summary.skipped += kept * manifest.noiseDraws;
        itemsDone += kept;
        summary.images += batch->views.size() * manifest.noiseDraws;
        if (todo.empty())
        {
          report();
        }
      }
      if (todo.empty())
      {
        continue;
      }
      try
      {
        RenderBatch(manifest,
                    geometry,
                    directory,
                    *batch,
                    todo,
                    [&]()
                    {
                      const std::lock_guard<std::mutex> hold(lock);
                      summary.rendered += manifest.noiseDraws;
                      ++itemsDone;
                      report();
                    });
      }
      catch (...)
      {
        // The first error stops the others at their next batch; it is thrown once they are done.
        const std::lock_guard<std::mutex> hold(lock);
        if (!failure)
        {
          failure = std::current_exception();
        }
        return;
      }
    }
  };
  if (workers == 1)
  {
    work(m);
  }
  else
  {
    // Each worker its share of the work units: the manifest's, or every core ITK would use.
    const unsigned total = m.imaging.imaging.workUnits > 0
                             ? m.imaging.imaging.workUnits
                             : static_cast<unsigned>(itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads());
    DatasetManifest share = m;
    share.imaging.imaging.workUnits = std::max(1u, total / workers);
    // ITK's object factories set themselves up on their first use, and two workers doing that at
    // once trip ITK 5.2's assertion in ObjectFactoryBase::RegisterInternal (seen in the Python
    // tests' runs): set them up here, before the workers start.
    itk::ObjectFactoryBase::CreateAllInstance("itkImageIOBase");
    std::vector<std::thread> threads;
    for (unsigned w = 0; w < workers; ++w)
    {
      threads.emplace_back(work, std::cref(share));
    }
    for (std::thread & t : threads)
    {
      t.join();
    }
  }
  if (failure)
  {
    std::rethrow_exception(failure);
  }
  if (options.finish)
  {
    summary.missingItems = FinishDataset(m, directory);
    summary.indexed = summary.missingItems == 0;
  }
  return summary;
}

} // namespace vdrr
