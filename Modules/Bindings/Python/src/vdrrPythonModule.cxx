// The `vesseldrr._vesseldrr` extension: the library's scenes, views and projectors for Python.
// Errors arrive as Python exceptions carrying the applications' one-line messages: a bad file or
// value as vesseldrr.InputError (a ValueError), other refusals as ValueError.
#include "vdrrInputError.h"
#include "vdrrPythonBindings.h"

#include "itkMacro.h"

PYBIND11_MODULE(_vesseldrr, m)
{
  m.doc() = "VesselDRR: digitally reconstructed radiographs of vessel trees (C++ core)";
  static pybind11::exception<vdrr::InputError> inputError(m, "InputError", PyExc_ValueError);
  pybind11::register_exception_translator(
    [](std::exception_ptr p)
    {
      try
      {
        if (p)
        {
          std::rethrow_exception(p);
        }
      }
      catch (const vdrr::InputError & e)
      {
        inputError(e.what());
      }
      catch (const itk::ExceptionObject & e)
      {
        // ITK's what() spans lines (file, line, class); its description is the one line.
        PyErr_SetString(PyExc_RuntimeError, e.GetDescription());
      }
    });
  vdrr::python::BindScene(m);
  vdrr::python::BindViews(m);
  vdrr::python::BindRender(m);
  vdrr::python::BindAngiogram(m);
  vdrr::python::BindDataset(m);
  vdrr::python::BindRegister(m);
}
