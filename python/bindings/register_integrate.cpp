#include <pybind11/complex.h>

#include "bindings.hpp"
#include "raildyn/integrate/equilibrium.hpp"
#include "raildyn/integrate/integrator.hpp"
#include "raildyn/integrate/linearize.hpp"

namespace raildyn::python {

void RegisterIntegrate(py::module_& m) {
  py::class_<IntegratorOptions>(m, "IntegratorOptions")
      .def(py::init<>())
      .def_readwrite("method", &IntegratorOptions::method)
      .def_readwrite("step", &IntegratorOptions::step)
      .def_readwrite("psi", &IntegratorOptions::psi)
      .def_readwrite("phi", &IntegratorOptions::phi)
      .def_readwrite("beta", &IntegratorOptions::beta)
      .def_readwrite("gamma", &IntegratorOptions::gamma)
      .def_readwrite("implicit_track", &IntegratorOptions::implicit_track)
      .def_readwrite("implicit_contacts", &IntegratorOptions::implicit_contacts)
      .def_readwrite("implicit_stiff_couplings", &IntegratorOptions::implicit_stiff_couplings)
      .def_readwrite("sequential_blocks", &IntegratorOptions::sequential_blocks)
      .def_readwrite("step_accelerations", &IntegratorOptions::step_accelerations)
      .def_readwrite("profile", &IntegratorOptions::profile)
      .def_readwrite("rho_infinity", &IntegratorOptions::rho_infinity)
      .def_readwrite("max_newton_iterations", &IntegratorOptions::max_newton_iterations)
      .def_readwrite("newton_rtol", &IntegratorOptions::newton_rtol)
      .def_readwrite("newton_atol", &IntegratorOptions::newton_atol)
      .def_readwrite("rtol", &IntegratorOptions::rtol)
      .def_readwrite("atol", &IntegratorOptions::atol)
      .def_readwrite("max_step", &IntegratorOptions::max_step)
      .def_readwrite("max_num_steps", &IntegratorOptions::max_num_steps)
      .def_readwrite("linear_solver", &IntegratorOptions::linear_solver)
      .def_readwrite("order", &IntegratorOptions::order)
      .def_readwrite("fixed_step", &IntegratorOptions::fixed_step)
      .def_readwrite("divergence_limit", &IntegratorOptions::divergence_limit);

  py::class_<Integrator>(m, "Integrator")
      .def_property_readonly("name", &Integrator::name)
      .def_property_readonly("is_fixed_step", &Integrator::is_fixed_step)
      .def("initialize", &Integrator::Initialize, py::arg("state"))
      .def(
          "advance_to",
          [](Integrator& integ, double t_out) {
            State s;
            {
              py::gil_scoped_release release;
              integ.AdvanceTo(t_out, s);
            }
            return s;
          },
          py::arg("t_out"))
      .def("statistics", &Integrator::Statistics);

  m.def(
      "make_integrator",
      [](std::shared_ptr<Model> model, const IntegratorOptions& o) { return MakeIntegrator(model, o); },
      py::arg("model"), py::arg("options"));
  m.def(
      "initialize_internal_states",
      [](std::shared_ptr<Model> model, State s) {
        InitializeInternalStates(*model, s);
        return s;
      },
      py::arg("model"), py::arg("state"));

  py::class_<EquilibriumOptions>(m, "EquilibriumOptions")
      .def(py::init<>())
      .def_readwrite("method", &EquilibriumOptions::method)
      .def_readwrite("tolerance", &EquilibriumOptions::tolerance)
      .def_readwrite("max_iterations", &EquilibriumOptions::max_iterations)
      .def_readwrite("held", &EquilibriumOptions::held)
      .def_readwrite("pseudo_time_step", &EquilibriumOptions::pseudo_time_step)
      .def_readwrite("continuation", &EquilibriumOptions::continuation);
  py::class_<EquilibriumResult>(m, "EquilibriumResult")
      .def_readonly("state", &EquilibriumResult::state)
      .def_readonly("iterations", &EquilibriumResult::iterations)
      .def_readonly("residual", &EquilibriumResult::residual)
      .def_readonly("statistics", &EquilibriumResult::statistics);
  m.def(
      "solve_equilibrium",
      [](std::shared_ptr<Model> model, const State& s, const EquilibriumOptions& o) {
        py::gil_scoped_release release;
        return SolveEquilibrium(model, s, o);
      },
      py::arg("model"), py::arg("state"), py::arg("options"));

  py::class_<LinearizedSystem>(m, "LinearizedSystem")
      .def_readonly("M", &LinearizedSystem::M)
      .def_readonly("C", &LinearizedSystem::C)
      .def_readonly("K", &LinearizedSystem::K)
      .def_readonly("A", &LinearizedSystem::A);
  py::class_<Mode>(m, "Mode")
      .def_readonly("eigenvalue", &Mode::eigenvalue)
      .def_readonly("frequency", &Mode::frequency)
      .def_readonly("damped_frequency", &Mode::damped_frequency)
      .def_readonly("damping_ratio", &Mode::damping_ratio)
      .def_readonly("kind", &Mode::kind)
      .def_readonly("shape", &Mode::shape)
      .def_readonly("participation", &Mode::participation);
  m.def(
      "linearize", [](std::shared_ptr<Model> model, const State& s) { return Linearize(*model, s); },
      py::arg("model"), py::arg("state"));
  m.def(
      "calc_modes", [](std::shared_ptr<Model> model, const State& s) { return CalcModes(*model, s); },
      py::arg("model"), py::arg("state"));
}

}  // namespace raildyn::python
