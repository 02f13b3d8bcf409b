// The run driver: chunked output, output-rate validation, divergence reporting.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "raildyn/io/simulation.hpp"
#include "raildyn/model/errors.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

// Everything a chunk callback was handed.
struct Recorder {
  int calls = 0;
  int channels = -1;
  std::vector<int> chunk_sizes;
  std::vector<double> times;
  std::vector<double> values;  // row-major
  ChunkCallback callback() {
    return [this](const double* t, const double* v, int samples, int nc) {
      ++calls;
      channels = nc;
      chunk_sizes.push_back(samples);
      times.insert(times.end(), t, t + samples);
      values.insert(values.end(), v, v + static_cast<size_t>(samples) * static_cast<size_t>(nc));
    };
  }
};

std::vector<Sensor> SdofSensors(const Model& model) {
  return ResolveSensors(model, {{"z", "coordinate", "mass.z", ""},
                                {"z_marker", "displacement", "mass_cg", "z"},
                                {"spring_fz", "force", "spring", "fz"},
                                {"zdot", "coordinate_rate", "mass.z", ""}});
}

IntegratorOptions Zhai(double step) { return samples::Method("zhai", step); }

// Reference: a run from 0 to t_end with output interval dt gives floor(t_end/dt) + 1 samples
// (t = 0 included); chunk_size 16 and 201 samples give 12 full chunks and one of 9, in order.
// Times are k dt to 1e-12 s; the marker displacement equals the coordinate (marker at the cg)
// and the spring-damper output (the wrench on marker i, the ground) is fz = k z + c z'
// (spring_damper.hpp; to rounding, 1e-12 of k * 10 mm).
TEST(Simulation, ChunkedOutputDeliversEverySampleInOrder) {
  const double k = 800.0, c = 4.0;
  const auto model = samples::MassSpringDamper(2.0, k, c);
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 5e-3;
  run.chunk_size = 16;
  Simulation sim(model, MakeIntegrator(model, Zhai(1e-3)), SdofSensors(*model), run);
  EXPECT_EQ(sim.NumSamples(0.0), 201);
  State state = model->MakeState();
  state.q[0] = 0.01;
  Recorder rec;
  const RunSummary summary = sim.Run(state, rec.callback(), nullptr);

  EXPECT_EQ(summary.status, "completed");
  EXPECT_EQ(summary.samples, 201);
  EXPECT_DOUBLE_EQ(summary.t_reached, 1.0);
  EXPECT_NEAR(state.time, 1.0, 1e-12);
  EXPECT_EQ(summary.statistics.at("steps"), 1000.0);
  ASSERT_EQ(rec.channels, 4);
  EXPECT_EQ(rec.calls, 13);
  ASSERT_EQ(rec.chunk_sizes.size(), 13u);
  for (size_t i = 0; i + 1 < rec.chunk_sizes.size(); ++i) EXPECT_EQ(rec.chunk_sizes[i], 16);
  EXPECT_EQ(rec.chunk_sizes.back(), 201 - 12 * 16);
  ASSERT_EQ(rec.times.size(), 201u);
  for (size_t i = 0; i < rec.times.size(); ++i) EXPECT_NEAR(rec.times[i], 5e-3 * static_cast<double>(i), 1e-12);
  EXPECT_DOUBLE_EQ(rec.values[0], 0.01);  // z at t = 0 is the initial state
  double spread = 0.0;
  for (size_t i = 0; i < rec.times.size(); ++i) {
    const double* row = &rec.values[4 * i];
    const double z = row[0], z_marker = row[1], fz = row[2], zdot = row[3];
    EXPECT_EQ(z, z_marker) << "sample " << i;
    EXPECT_NEAR(fz, k * z + c * zdot, 1e-12 * k * 0.01) << "sample " << i;
    spread = std::max(spread, std::abs(z - 0.01));
  }
  EXPECT_GT(spread, 0.01);  // the mass actually oscillated
  // The final state handed back is the last sample.
  EXPECT_EQ(state.q[0], rec.values[4 * 200]);
}

TEST(Simulation, AdaptiveIntegratorSamplesOnTheOutputGrid) {
  // CVODE takes its own steps; samples still come every output interval (to 1e-12 s).
  const auto model = samples::MassSpringDamper(2.0, 800.0, 4.0);
  IntegratorOptions o;
  o.method = "cvode";
  o.step = 0.0;
  RunOptions run;
  run.t_end = 0.5;
  run.output_interval = 1e-2;
  run.chunk_size = 1000;
  Simulation sim(model, MakeIntegrator(model, o), SdofSensors(*model), run);
  State state = model->MakeState();
  state.q[0] = 0.01;
  Recorder rec;
  sim.Run(state, rec.callback(), nullptr);
  ASSERT_EQ(rec.times.size(), 51u);
  EXPECT_EQ(rec.calls, 1);
  for (size_t i = 0; i < rec.times.size(); ++i) EXPECT_NEAR(rec.times[i], 1e-2 * static_cast<double>(i), 1e-12);
}

TEST(Simulation, ProgressCallbackCanStopTheRun) {
  const auto model = samples::MassSpringDamper(2.0, 800.0, 4.0);
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 1e-2;
  run.progress_interval = 0.0;  // report after every sample
  Simulation sim(model, MakeIntegrator(model, Zhai(1e-3)), SdofSensors(*model), run);
  State state = model->MakeState();
  Recorder rec;
  const RunSummary summary =
      sim.Run(state, rec.callback(), [](double t_sim, double t_end, double) { return t_sim < 0.3 - 1e-9; });
  EXPECT_EQ(summary.status, "stopped");
  EXPECT_NEAR(summary.t_reached, 0.3, 1e-12);
  EXPECT_EQ(summary.samples, 31);
  EXPECT_EQ(rec.times.size(), 31u);  // samples taken before the stop are delivered
}

// An output rate above the step rate of a fixed-step integrator cannot be honoured.
TEST(Simulation, OutputRateAboveStepRateThrows) {
  const auto model = samples::MassSpringDamper(2.0, 800.0, 0.0);
  RunOptions run;
  run.output_interval = 5e-4;  // 2000 Hz with a step of 1e-3 s (1000 Hz)
  try {
    Simulation sim(model, MakeIntegrator(model, Zhai(1e-3)), {}, run);
    FAIL() << "no ModelError for an output rate above the step rate";
  } catch (const ModelError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("output_rate"), std::string::npos) << what;
    EXPECT_NE(what.find("2000"), std::string::npos) << what;
  }
}

TEST(Simulation, OutputIntervalMustBeWholeSteps) {
  const auto model = samples::MassSpringDamper(2.0, 800.0, 0.0);
  RunOptions run;
  run.output_interval = 1.5e-3;
  try {
    Simulation sim(model, MakeIntegrator(model, Zhai(1e-3)), {}, run);
    FAIL() << "no ModelError for an output interval of 1.5 steps";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("output_interval"), std::string::npos) << e.what();
  }
}

// Divergence: Zhai's explicit method is only conditionally stable (limit of the order of
// w h = 2). m = 2 kg, k = 800 N/m (w = 20 rad/s) with h = 0.5 s (w h = 10) grows by ~(w h)^2 per
// step and overflows after ~150 steps (without the runaway limit). Expected: DivergenceError at t > 0 naming the body
// "mass"; every sample before the divergence (one per step, t = 0 .. t_div - h) was handed to
// the chunk callback before the exception reached the caller.
TEST(Simulation, DivergenceNamesComponentAndFlushesSamplesFirst) {
  const double h = 0.5;
  const auto model = samples::MassSpringDamper(2.0, 800.0, 0.0);
  // chunk_size 7: several full chunks, then the rest at the failure; chunk_size 4096 (more than
  // the run produces before it diverges): every sample arrives only through the flush on failure.
  for (int chunk : {7, 4096}) {
    SCOPED_TRACE("chunk_size " + std::to_string(chunk));
    RunOptions run;
    run.t_end = 1e4;
    run.output_interval = h;
    run.chunk_size = chunk;
    IntegratorOptions o = Zhai(h);
    o.divergence_limit = std::numeric_limits<double>::infinity();  // to overflow: many samples first
    Simulation sim(model, MakeIntegrator(model, o), SdofSensors(*model), run);
    State state = model->MakeState();
    state.q[0] = 0.01;
    Recorder rec;
    bool thrown = false;
    try {
      sim.Run(state, rec.callback(), nullptr);
    } catch (const DivergenceError& e) {
      thrown = true;
      // At the moment the exception reaches the caller the callback has seen the samples.
      const long delivered = static_cast<long>(rec.times.size());
      EXPECT_GT(e.time(), 0.0);
      EXPECT_LT(e.time(), run.t_end);
      EXPECT_EQ(e.component(), "mass");
      EXPECT_NE(std::string(e.what()).find("mass.z"), std::string::npos) << e.what();
      EXPECT_EQ(delivered, std::lround(e.time() / h)) << "t_div = " << e.time();
      EXPECT_GT(delivered, 7);
      ASSERT_FALSE(rec.times.empty());
      EXPECT_NEAR(rec.times.back(), e.time() - h, 1e-9);
      // The state channels (z, marker z, z') of every delivered sample are finite: the run
      // stops at the first non-finite state. (Derived channels of the last sample, such as the
      // spring force k z, may already have overflowed; see the report on sensor finiteness.)
      for (size_t i = 0; i < rec.times.size(); ++i)
        for (int c : {0, 1, 3}) EXPECT_TRUE(std::isfinite(rec.values[4 * i + static_cast<size_t>(c)])) << "sample " << i;
    }
    EXPECT_TRUE(thrown) << "no DivergenceError";
  }
}

// An exception from the chunk callback propagates; the run does not go on silently.
TEST(Simulation, CallbackExceptionPropagates) {
  const auto model = samples::MassSpringDamper(2.0, 800.0, 0.0);
  RunOptions run;
  run.t_end = 1.0;
  run.output_interval = 1e-2;
  run.chunk_size = 10;
  Simulation sim(model, MakeIntegrator(model, Zhai(1e-3)), SdofSensors(*model), run);
  State state = model->MakeState();
  int calls = 0;
  EXPECT_THROW(sim.Run(
                   state,
                   [&](const double*, const double*, int, int) {
                     ++calls;
                     throw std::runtime_error("disk full");
                   },
                   nullptr),
               std::runtime_error);
  EXPECT_EQ(calls, 1);  // not called again with the same samples
}

}  // namespace
}  // namespace raildyn
