// vesseldrr.register: 2-D/3-D registration of a tree to angiogram frames given as NumPy arrays
// (RegisterPose, the same function vdrr-register runs), the GIL released while it runs.
#include "vdrrPythonBindings.h"

#include "vdrrInputError.h"
#include "vdrrJsonWriter.h"
#include "vdrrPoseRegistration.h"
#include "vdrrSceneTransform.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;

namespace vdrr::python
{

namespace
{

/** A frame as an OpenCV image (a copy): 2-D, uint8 or uint16. */
cv::Mat
FrameOf(const py::array & array, std::size_t index)
{
  const std::string name = "images[" + std::to_string(index) + "]";
  if (array.ndim() != 2)
  {
    throw InputError(
      name, "shape", "expected a 2-D array (rows, columns), got " + std::to_string(array.ndim()) + " dimensions");
  }
  const int rows = static_cast<int>(array.shape(0));
  const int columns = static_cast<int>(array.shape(1));
  if (py::isinstance<py::array_t<std::uint8_t>>(array))
  {
    const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
    return cv::Mat(rows, columns, CV_8U, const_cast<std::uint8_t *>(a.data())).clone();
  }
  if (py::isinstance<py::array_t<std::uint16_t>>(array))
  {
    const auto a = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(array);
    return cv::Mat(rows, columns, CV_16U, const_cast<std::uint16_t *>(a.data())).clone();
  }
  throw InputError(
    name, "dtype", "expected uint8 or uint16 (a displayed frame), got " + py::str(array.dtype()).cast<std::string>());
}

py::dict
Register(const PyScene & scene,
         const PyViews & views,
         const std::vector<py::array> & images,
         bool scale,
         const std::optional<py::array_t<double, py::array::c_style | py::array::forcecast>> & initial,
         double searchMm,
         double pointStepMm,
         unsigned imageIterations)
{
  std::vector<cv::Mat> frames;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < images.size(); ++i)
  {
    frames.push_back(FrameOf(images[i], i));
    names.push_back("images[" + std::to_string(i) + "]");
  }
  PoseRegistrationOptions options;
  options.scale = scale;
  options.searchMm = searchMm;
  options.pointStepMm = pointStepMm;
  options.imageIterations = imageIterations;
  if (initial)
  {
    if (initial->ndim() != 2 || initial->shape(0) != 4 || initial->shape(1) != 4)
    {
      throw std::invalid_argument("initial: expected a 4x4 array");
    }
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c < 4; ++c)
      {
        options.initial(r, c) = initial->at(r, c);
      }
    }
  }
  const auto compiled = scene.Compiled(SceneGeometryOptions().sectionLength);
  PoseRegistrationResult result;
  {
    py::gil_scoped_release release;
    result = RegisterPose(*compiled, *views.geometry, frames, names, options, "scene");
  }
  py::array_t<double> matrix({ 4, 4 });
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      matrix.mutable_at(r, c) = result.matrix(r, c);
    }
  }
  SceneFile moved = *scene.file;
  moved.scene = SimilarityTransformedScene(moved.scene, result.matrix);
  PyScene movedScene;
  movedScene.file = std::make_shared<const SceneFile>(std::move(moved));
  py::dict out;
  out["matrix"] = matrix;
  out["scene"] = movedScene;
  out["pose"] = JsonText(PoseToJson(result));
  out["report"] = JsonText(RegistrationReportToJson(result, options));
  out["seconds"] = result.seconds;
  return out;
}

} // namespace

void
BindRegister(py::module_ & m)
{
  m.def("_register",
        &Register,
        py::arg("scene"),
        py::arg("views"),
        py::arg("images"),
        py::arg("scale"),
        py::arg("initial"),
        py::arg("search_mm"),
        py::arg("point_step"),
        py::arg("image_iterations"));
}

} // namespace vdrr::python
