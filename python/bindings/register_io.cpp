#include "bindings.hpp"
#include "raildyn/io/simulation.hpp"

namespace raildyn::python {

void RegisterIo(py::module_& m) {
  py::class_<SensorSpec>(m, "SensorSpec")
      .def(py::init<std::string, std::string, std::string, std::string>(), py::arg("name"),
           py::arg("quantity"), py::arg("target") = "", py::arg("component") = "")
      .def_readwrite("name", &SensorSpec::name)
      .def_readwrite("quantity", &SensorSpec::quantity)
      .def_readwrite("target", &SensorSpec::target)
      .def_readwrite("component", &SensorSpec::component);

  py::class_<TrackWindow>(m, "TrackWindow")
      .def(py::init<>())
      .def_readwrite("period", &TrackWindow::period)
      .def_readwrite("from_", &TrackWindow::from)
      .def_readwrite("from_states", &TrackWindow::from_states)
      .def_readwrite("trigger_marker", &TrackWindow::trigger_marker)
      .def_readwrite("trigger_x", &TrackWindow::trigger_x);

  py::class_<RunOptions>(m, "RunOptions")
      .def(py::init<>())
      .def_readwrite("t_end", &RunOptions::t_end)
      .def_readwrite("output_interval", &RunOptions::output_interval)
      .def_readwrite("chunk_size", &RunOptions::chunk_size)
      .def_readwrite("progress_interval", &RunOptions::progress_interval);

  py::class_<RunSummary>(m, "RunSummary")
      .def_readonly("status", &RunSummary::status)
      .def_readonly("t_start", &RunSummary::t_start)
      .def_readonly("t_reached", &RunSummary::t_reached)
      .def_readonly("samples", &RunSummary::samples)
      .def_readonly("wall_seconds", &RunSummary::wall_seconds)
      .def_readonly("statistics", &RunSummary::statistics);

  py::class_<Simulation>(m, "Simulation")
      .def(py::init([](std::shared_ptr<Model> model, const IntegratorOptions& integrator,
                       const std::vector<SensorSpec>& sensors, const RunOptions& run, const TrackWindow& window) {
             auto integ = MakeIntegrator(model, integrator);
             integ->SetTrackWindow(window);
             return std::make_unique<Simulation>(model, std::move(integ), ResolveSensors(*model, sensors), run);
           }),
           py::arg("model"), py::arg("integrator"), py::arg("sensors"), py::arg("run"),
           py::arg("window") = TrackWindow())
      .def_property_readonly("channels",
                             [](const Simulation& s) {
                               std::vector<std::tuple<std::string, std::string, std::string>> out;
                               for (const Sensor& sn : s.sensors()) out.emplace_back(sn.name, sn.unit, sn.description);
                               return out;
                             })
      .def_property_readonly("integrator_name", [](const Simulation& s) { return s.integrator().name(); })
      .def("num_samples", &Simulation::NumSamples, py::arg("t_start"))
      .def(
          "run",
          [](Simulation& sim, State& state, py::object on_chunk, py::object on_progress) {
            // The loop runs without the GIL; callbacks take it back. A pending KeyboardInterrupt
            // (Ctrl-C) surfaces at the next progress report.
            ChunkCallback chunk = [&](const double* times, const double* values, int n, int nc) {
              py::gil_scoped_acquire acquire;
              py::array_t<double> t(n, times);
              py::array_t<double> v({n, nc}, values);
              if (!on_chunk.is_none()) on_chunk(t, v);
            };
            ProgressCallback progress = [&](double t_sim, double t_end, double wall) {
              py::gil_scoped_acquire acquire;
              if (PyErr_CheckSignals() != 0) throw py::error_already_set();
              if (on_progress.is_none()) return true;
              py::object r = on_progress(t_sim, t_end, wall);
              return r.is_none() || r.cast<bool>();
            };
            RunSummary summary;
            {
              py::gil_scoped_release release;
              summary = sim.Run(state, chunk, progress);
            }
            return summary;
          },
          py::arg("state"), py::arg("on_chunk"), py::arg("on_progress"));
}

}  // namespace raildyn::python
