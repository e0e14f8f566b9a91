// vesseldrr.Dataset: a dataset manifest rendered on the fly, tree by tree, through DatasetTree (the
// class vdrr-dataset writes its files from), so that an iterator in Python yields the images and
// labels vdrr-dataset would write, with the same seeds whatever the split over workers.
#include "vdrrPythonBindings.h"

#include "vdrrCentrelineProjection.h"
#include "vdrrDatasetTree.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstring>
#include <filesystem>
#include <memory>

namespace py = pybind11;

namespace vdrr::python
{

namespace
{

struct PyDataset
{
  std::shared_ptr<const DatasetManifest> manifest;
  std::shared_ptr<const ProjectionGeometry> geometry;
};

template<typename TPixel>
py::array_t<TPixel>
Copy(const itk::Image<TPixel, 2> * image)
{
  const auto size = image->GetLargestPossibleRegion().GetSize();
  py::array_t<TPixel> out({ static_cast<py::ssize_t>(size[1]), static_cast<py::ssize_t>(size[0]) });
  std::memcpy(out.mutable_data(), image->GetBufferPointer(), size[0] * size[1] * sizeof(TPixel));
  return out;
}

/** Every image of tree `t` (views × noise draws, view-major), each a dict of arrays and indices. */
py::list
RenderTree(const PyDataset & d, unsigned t)
{
  if (t >= d.manifest->trees)
  {
    throw py::index_error("tree " + std::to_string(t) + ": the dataset has " + std::to_string(d.manifest->trees) +
                          " trees");
  }
  const unsigned views = static_cast<unsigned>(d.geometry->NumberOfViews());
  // One DatasetTree for every view, or with imaging drawn per view one per view (as the run makes them).
  std::vector<std::unique_ptr<DatasetTree>> trees;
  std::vector<AngiogramRenderer::DisplayedView> displayed;
  {
    py::gil_scoped_release release;
    for (unsigned v = 0; v < views; ++v)
    {
      if (trees.empty() || d.manifest->imagingPerView)
      {
        const std::vector<unsigned> only =
          d.manifest->imagingPerView ? std::vector<unsigned> { v } : std::vector<unsigned> {};
        trees.push_back(std::make_unique<DatasetTree>(*d.manifest, *d.geometry, t, "tree-" + std::to_string(t), only));
      }
      // What a view's draws share is made once, as the dataset run makes it.
      const AngiogramRenderer::ExposedView exposed = trees.back()->Expose(v);
      for (unsigned n = 0; n < d.manifest->noiseDraws; ++n)
        displayed.push_back(trees.back()->Display(exposed, v, n));
    }
  }
  const py::object loads = py::module_::import("json").attr("loads");
  const std::size_t perView = static_cast<std::size_t>(d.geometry->Detector().size[0]) * d.geometry->Detector().size[1];
  py::list samples;
  for (unsigned v = 0; v < views; ++v)
  {
    const DatasetTree * tree = trees[d.manifest->imagingPerView ? v : 0].get();
    const AngiogramSequenceFrame & frame = tree->Frame();
    const unsigned local = tree->FrameIndex(v);
    py::array_t<float> iodine({ static_cast<py::ssize_t>(d.geometry->Detector().size[1]),
                                static_cast<py::ssize_t>(d.geometry->Detector().size[0]) });
    std::memcpy(
      iodine.mutable_data(), frame.rendered.iodine->GetBufferPointer() + local * perView, perView * sizeof(float));
    py::dict labels;
    if (tree->Settings().labels)
    {
      const AngiogramViewLabels & l = frame.labels[local];
      labels["mask"] = Copy(l.mask.GetPointer());
      labels["labels"] = Copy(l.labels.GetPointer());
      labels["segments"] = Copy(l.segments.GetPointer());
      labels["depth"] = Copy(l.depth.GetPointer());
      labels["centrelines"] = loads(CentrelinesToJson(d.geometry->View(v), l.centrelines, l.lesions).dump());
    }
    for (unsigned n = 0; n < d.manifest->noiseDraws; ++n)
    {
      const AngiogramRenderer::DisplayedView & shown = displayed[v * d.manifest->noiseDraws + n];
      py::dict sample; // a dict of its own: py::dict(labels) would be the same object
      for (const auto & item : labels)
      {
        sample[item.first] = item.second;
      }
      if (shown.image)
        sample["image"] = Copy(shown.image.GetPointer());
      else
        sample["image"] = Copy(shown.image16.GetPointer());
      sample["iodine"] = iodine;
      sample["tree"] = t;
      sample["tree_seed"] = tree->Seed();
      sample["tree_source"] = tree->Source();
      sample["view"] = v;
      sample["view_name"] = d.geometry->View(v).Name();
      sample["noise_draw"] = n;
      sample["noise_seed"] = DatasetNoiseSeed(*d.manifest, t, v, n);
      sample["path"] = DatasetImagePath(t, v, n);
      samples.append(sample);
    }
  }
  return samples;
}

} // namespace

void
BindDataset(py::module_ & m)
{
  py::class_<PyDataset>(m, "Dataset", "A dataset manifest (vdrr-dataset's), rendered on the fly tree by tree")
    .def(py::init(
           [](const std::filesystem::path & path)
           {
             auto manifest = std::make_shared<const DatasetManifest>(ReadDatasetManifest(path.string()));
             auto geometry = std::make_shared<const ProjectionGeometry>(DatasetViews(*manifest));
             return PyDataset { manifest, geometry };
           }),
         py::arg("manifest"))
    .def_property_readonly("trees", [](const PyDataset & d) { return d.manifest->trees; })
    .def_property_readonly("noise_draws", [](const PyDataset & d) { return d.manifest->noiseDraws; })
    .def_property_readonly("views", [](const PyDataset & d) { return PyViews { d.geometry }; })
    .def("__len__",
         [](const PyDataset & d)
         { return std::size_t(d.manifest->trees) * d.geometry->NumberOfViews() * d.manifest->noiseDraws; })
    .def(
      "render_tree",
      &RenderTree,
      py::arg("tree"),
      "Every image of one tree (views x noise draws): dicts with 'image', 'iodine', with labels 'mask', "
      "'labels', 'segments', 'depth', 'centrelines', and the indices and seeds of vdrr-dataset's index.csv ('path' is "
      "where vdrr-dataset writes the image)");
}

} // namespace vdrr::python
