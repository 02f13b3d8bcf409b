#pragma once
/// @file
/// The run driver: integrates from the initial state to t_end, samples the sensors every
/// output interval (independent of the integrator's step), and hands the samples over in
/// chunks of `chunk_size` rows, so memory stays bounded for any run length. The loop has no
/// Python in it and allocates nothing per step; the callbacks are called once per chunk and at
/// most once per `progress_interval` of wall time.
/// On a failure (divergence, solver error, an exception from a callback) the samples already
/// taken are handed over first, then the error propagates. A DivergenceError gets its hint here
/// (the step against the stable step of the fastest mode about the start, stability.hpp), and a
/// StateRangeError after the first sample (a step took a component out of its range: a wheelset
/// beyond its contact table) becomes a DivergenceError; at the first sample it stays a ModelError
/// (the start state is invalid input).
#include <functional>
#include <string>
#include <vector>

#include "raildyn/integrate/integrator.hpp"
#include "raildyn/io/sensor.hpp"

namespace raildyn {

struct RunOptions {
  double t_end = 1.0;            ///< [s]
  double output_interval = 1e-3; ///< [s]
  int chunk_size = 4096;         ///< samples per chunk
  double progress_interval = 0.5; ///< wall seconds between progress reports
};

/// times: num_samples; values: num_samples x num_channels, row-major.
using ChunkCallback =
    std::function<void(const double* times, const double* values, int num_samples, int num_channels)>;
/// Reports simulated time, end time and wall time; returns false to stop the run cleanly.
using ProgressCallback = std::function<bool(double t_sim, double t_end, double wall_seconds)>;

struct RunSummary {
  std::string status;  ///< "completed" or "stopped" (progress callback asked to stop)
  double t_start = 0.0;
  double t_reached = 0.0;
  long samples = 0;
  double wall_seconds = 0.0;
  IntegratorStatistics statistics;
};

class Simulation {
 public:
  /// Validates the output interval against the integrator (a fixed-step method needs an output
  /// interval that is a whole number >= 1 of steps) and resolves the sensors.
  Simulation(std::shared_ptr<const Model> model, std::unique_ptr<Integrator> integrator,
             std::vector<Sensor> sensors, RunOptions options);

  const std::vector<Sensor>& sensors() const { return sensors_; }
  const Integrator& integrator() const { return *integrator_; }
  long NumSamples(double t_start) const;  ///< samples a run from t_start to t_end produces
  /// Runs from `state` (updated to the final state).
  RunSummary Run(State& state, const ChunkCallback& on_chunk, const ProgressCallback& on_progress);

 private:
  std::shared_ptr<const Model> model_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<Sensor> sensors_;
  RunOptions options_;
};

}  // namespace raildyn
