#include "raildyn/io/simulation.hpp"

#include <chrono>
#include <cmath>

#include "raildyn/integrate/stability.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"

namespace raildyn {

Simulation::Simulation(std::shared_ptr<const Model> model, std::unique_ptr<Integrator> integrator,
                       std::vector<Sensor> sensors, RunOptions options)
    : model_(std::move(model)), integrator_(std::move(integrator)), sensors_(std::move(sensors)),
      options_(options) {
  if (!integrator_) throw ModelError("simulation: no integrator");
  if (!(std::isfinite(options_.t_end)))
    throw ModelError(InvalidField("run", "options", "t_end", FormatNumber(options_.t_end), "a finite end time in s"));
  if (!(std::isfinite(options_.output_interval) && options_.output_interval > 0.0))
    throw ModelError(InvalidField("run", "options", "output_interval", FormatNumber(options_.output_interval),
                                  "an interval > 0 s"));
  if (options_.chunk_size < 1)
    throw ModelError(InvalidField("run", "options", "chunk_size", std::to_string(options_.chunk_size), "a count >= 1"));
  if (integrator_->is_fixed_step()) {
    const double h = integrator_->step();
    const double ratio = options_.output_interval / h;
    if (ratio < 1.0 - 1e-9)
      throw ModelError(InvalidField("run", "options", "output_rate", FormatNumber(1.0 / options_.output_interval) + " Hz",
                                    "at most the step rate of the " + integrator_->name() + " integrator, " +
                                        FormatNumber(1.0 / h) + " Hz (step " + FormatNumber(h) + " s)"));
    if (std::abs(ratio - std::round(ratio)) > 1e-6 * ratio)
      throw ModelError(InvalidField("run", "options", "output_interval", FormatNumber(options_.output_interval) + " s",
                                    "a whole number of integrator steps of " + FormatNumber(h) + " s"));
  }
}

long Simulation::NumSamples(double t_start) const {
  if (options_.t_end < t_start) return 0;
  return static_cast<long>(std::floor((options_.t_end - t_start) / options_.output_interval + 1e-9)) + 1;
}

RunSummary Simulation::Run(State& state, const ChunkCallback& on_chunk, const ProgressCallback& on_progress) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  auto wall = [&]() { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  if (options_.t_end < state.time)
    throw ModelError(InvalidField("run", "options", "t_end", FormatNumber(options_.t_end) + " s",
                                  "an end time >= the initial time " + FormatNumber(state.time) + " s"));
  const int nc = static_cast<int>(sensors_.size());
  const int chunk = options_.chunk_size;
  std::vector<double> times(static_cast<size_t>(chunk));
  std::vector<double> values(static_cast<size_t>(chunk) * static_cast<size_t>(std::max(nc, 1)));
  Workspace ws = model_->MakeWorkspace();
  RunSummary summary;
  summary.status = "completed";
  summary.t_start = state.time;
  summary.t_reached = state.time;
  int filled = 0;
  // with IntegratorOptions::profile: the wall time in the integrator, the sampling and the output
  const bool profile = integrator_->options().profile;
  double integration_s = 0.0, sampling_s = 0.0, output_s = 0.0;
  auto clock = [&]() { return profile ? wall() : 0.0; };
  auto flush = [&]() {
    const int count = filled;
    filled = 0;  // a callback that throws is not called again with the same samples
    const double t_flush = clock();
    if (count > 0 && on_chunk) on_chunk(times.data(), values.data(), count, nc);
    output_s += clock() - t_flush;
  };
  auto add_times = [&]() {
    if (!profile) return;
    summary.statistics["seconds_integration"] = integration_s;
    summary.statistics["seconds_sampling"] = sampling_s;
    summary.statistics["seconds_output"] = output_s;
  };
  const long total = NumSamples(state.time);
  const double t0 = state.time;
  const State start = state;  // the reference of a divergence's hint (copied once, before the loop)
  double last_report = 0.0;
  long k = 0;
  // A divergence is handed over with a hint, after the samples taken (they are flushed first).
  auto diverged = [&](const DivergenceError& e) {
    summary.statistics = integrator_->Statistics();
    // a sample at the failure's time (its state finite, its forces not: sensors that need no
    // accelerations do not evaluate them) is not a result
    while (filled > 0 && times[static_cast<size_t>(filled) - 1] >= e.time()) {
      --filled;
      --summary.samples;
    }
    if (filled > 0) summary.t_reached = times[static_cast<size_t>(filled) - 1];
    flush();
    if (!e.hint().empty()) return e;
    return e.WithHint(DivergenceHint(*model_, *integrator_, start, e));
  };
  try {
    integrator_->Initialize(state);
    // the start's forces, whatever the sensors read: a start outside an element's range (a
    // wheelset off its contact table) is the user's invalid input (StateRangeError at k = 0)
    Evaluate(*model_, state, ws, EvaluationScope::kDynamics);
    for (k = 0; k < total; ++k) {
      const double t = t0 + static_cast<double>(k) * options_.output_interval;
      const double t_step = clock();
      if (k > 0) integrator_->AdvanceTo(t, state);
      state.time = t;
      const double t_sample = clock();
      SampleSensors(*model_, sensors_, state, ws, values.data() + static_cast<size_t>(filled) * nc,
                    integrator_->accelerations());
      sampling_s += clock() - t_sample;
      integration_s += t_sample - t_step;
      times[static_cast<size_t>(filled)] = t;
      ++filled;
      ++summary.samples;
      summary.t_reached = t;
      if (filled == chunk) flush();
      if (on_progress && (wall() - last_report >= options_.progress_interval || k + 1 == total)) {
        last_report = wall();
        if (!on_progress(t, options_.t_end, last_report)) {
          summary.status = "stopped";
          break;
        }
      }
    }
    flush();
  } catch (const DivergenceError& e) {
    throw diverged(e);
  } catch (const StateRangeError& e) {
    // at the start (the first sample) the state is the user's: invalid input; after a step the
    // run took it there: a divergence
    if (k == 0) {
      summary.statistics = integrator_->Statistics();
      flush();
      throw;
    }
    throw diverged(DivergenceError(e.time(), e.component(), e.detail(), e.state()));
  } catch (...) {
    summary.statistics = integrator_->Statistics();
    flush();
    throw;
  }
  summary.wall_seconds = wall();
  summary.statistics = integrator_->Statistics();
  add_times();
  return summary;
}

}  // namespace raildyn
