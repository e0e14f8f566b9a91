#ifndef vdrrPythonBindings_h
#define vdrrPythonBindings_h

// The pieces of the `vesseldrr` Python module (vdrrPythonModule.cxx assembles them): each binds one
// part of the library, so that the module wraps the library, not the applications.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrSceneJson.h"

#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <mutex>

namespace vdrr::python
{

/** What `vesseldrr.Scene` holds: a scene as its file gave it (its own views included), shared by
 * the Python objects and renders that use it, and the scene compiled for each section length a
 * render asked for (compiled once, by the first render that needs it, under a lock: Python threads
 * render the same scene at once). */
struct PyScene
{
  std::shared_ptr<const SceneFile> file;

  /** The compiled scene for `sectionLength` mm, made on first use. */
  std::shared_ptr<const CompiledScene> Compiled(double sectionLength) const;

private:
  struct Cache
  {
    std::mutex mutex;
    std::map<double, std::shared_ptr<const CompiledScene>> compiled;
  };
  std::shared_ptr<Cache> m_Cache = std::make_shared<Cache>();
};

/** What `vesseldrr.Views` holds: the projection geometry, immutable once made. */
struct PyViews
{
  std::shared_ptr<const ProjectionGeometry> geometry;
};

/** read_scene, generate_tree, scene_from_centrelines and the Scene class. */
void BindScene(pybind11::module_ & m);
/** read_views, carm_views, views_from_matrices, views_from_camera and the Views class. */
void BindViews(pybind11::module_ & m);
/** render: line integrals (and labels) as NumPy arrays, the GIL released while the projector runs. */
void BindRender(pybind11::module_ & m);
/** _angiogram: the synthetic-angiogram chain, its frames and labels as arrays. */
void BindAngiogram(pybind11::module_ & m);
/** Dataset: a manifest rendered on the fly, tree by tree (DatasetTree). */
void BindDataset(pybind11::module_ & m);
/** _register: 2-D/3-D registration of a scene to frames (RegisterPose). */
void BindRegister(pybind11::module_ & m);

} // namespace vdrr::python

#endif
