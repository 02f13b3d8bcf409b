#include <sundials/sundials_version.h>

#include "bindings.hpp"
#include "raildyn/model/errors.hpp"

namespace raildyn::python {

// Exceptions are the Python classes of raildyn.errors, so they carry attributes (time,
// component) and can be caught without importing the extension.
namespace {
// Leaked on purpose: the translator may run until interpreter shutdown.
py::object* model_error = nullptr;
py::object* solver_error = nullptr;
py::object* divergence_error = nullptr;
}  // namespace

void RegisterErrors(py::module_& m) {
  py::module_ errors = py::module_::import("raildyn.errors");
  model_error = new py::object(errors.attr("ModelError"));
  solver_error = new py::object(errors.attr("SolverError"));
  divergence_error = new py::object(errors.attr("DivergenceError"));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const DivergenceError& e) {
      py::dict state;
      for (const StateValue& v : e.state()) state[py::str(v.name)] = v.value;
      py::object exc = (*divergence_error)(e.what(), e.time(), e.component(), state, e.hint());
      PyErr_SetObject(divergence_error->ptr(), exc.ptr());
    } catch (const SolverError& e) {
      PyErr_SetString(solver_error->ptr(), e.what());
    } catch (const ModelError& e) {
      PyErr_SetString(model_error->ptr(), e.what());
    }
  });
}

}  // namespace raildyn::python

PYBIND11_MODULE(_core, m) {
  namespace rp = raildyn::python;
  m.doc() = "raildyn compiled core (thin bindings; use the raildyn package)";
  m.attr("__version__") = RAILDYN_VERSION;
  m.attr("sundials_version") = SUNDIALS_VERSION;
  m.attr("eigen_version") = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                            "." + std::to_string(EIGEN_MINOR_VERSION);
  rp::RegisterErrors(m);
  rp::RegisterModel(m);
  rp::RegisterIntegrate(m);
  rp::RegisterIo(m);
  rp::RegisterContact(m);
  rp::RegisterSuspension(m);
}
