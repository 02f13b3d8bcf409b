// bench_chain: throughput and memory of the run loop on a fixed-free chain of N masses.
//
// Model (tests/cpp/sample_models.hpp, samples::Chain): N bodies of m = 100 kg on dof z, linked
// by spring-dampers k = 1e6 N/m, c = 200 N s/m, the first one to ground; highest natural
// frequency ~ 2 sqrt(k/m) = 200 rad/s, so Zhai's explicit step h = 1e-4 s has w h = 0.02.
// Initial state: every mass moving down at 0.1 m/s.
// Sensors: mass_0.z, mass_<N-1>.z, spring_0 fz, the mid mass's marker velocity and the last
// marker's acceleration, sampled every --output-every steps; the chunk callback discards them.
//
// Usage:
//   bench_chain [--masses N] [--steps S] [--method M] [--dt H] [--output-every K]
//   bench_chain --memory-scaling S1,S2,... [--masses N] ...
// The first form warms up (a short run on a fresh integrator), runs S steps through
// raildyn::Simulation and prints one JSON object. The second runs each step count in a fresh
// child process and prints one JSON object with a list of runs and their peak RSS, showing that
// memory does not grow with the run length (samples are handed over in bounded chunks).
//
// Examples:
//   build/release/bench/bench_chain --masses 1000 --steps 10000
//   build/release/bench/bench_chain --masses 100000 --steps 200
//   build/release/bench/bench_chain --masses 1000 --memory-scaling 1e4,1e5
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "raildyn/io/simulation.hpp"
#include "sample_models.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  int masses = 1000;
  long steps = 10000;
  std::string method = "zhai";
  double dt = 1e-4;
  long output_every = 10;
  std::vector<long> memory_scaling;  // empty: single run
};

[[noreturn]] void Usage(const std::string& problem) {
  std::cerr << "bench_chain: " << problem << "\n"
            << "usage: bench_chain [--masses N] [--steps S] [--method zhai|newmark|generalized_alpha|arkode|cvode]\n"
            << "                   [--dt H] [--output-every K] [--memory-scaling S1,S2,...]\n";
  std::exit(2);
}

// Accepts "100000" as well as "1e5".
long ParseCount(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used != text.size() || !(value >= 1.0) || value != std::floor(value) || value > 1e15) throw std::invalid_argument(text);
    return static_cast<long>(value);
  } catch (const std::exception&) {
    Usage(flag + " expects a whole number >= 1, got '" + text + "'");
  }
}

Options Parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") Usage("help");
    if (i + 1 >= argc) Usage(flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--masses") {
      o.masses = static_cast<int>(ParseCount(flag, value));
    } else if (flag == "--steps") {
      o.steps = ParseCount(flag, value);
    } else if (flag == "--method") {
      o.method = value;
    } else if (flag == "--dt") {
      try {
        o.dt = std::stod(value);
      } catch (const std::exception&) {
        Usage("--dt expects a step in s, got '" + value + "'");
      }
      if (!(o.dt > 0.0) || !std::isfinite(o.dt)) Usage("--dt expects a step > 0 s");
    } else if (flag == "--output-every") {
      o.output_every = ParseCount(flag, value);
    } else if (flag == "--memory-scaling") {
      std::stringstream list(value);
      std::string item;
      while (std::getline(list, item, ',')) o.memory_scaling.push_back(ParseCount(flag, item));
      if (o.memory_scaling.empty()) Usage("--memory-scaling expects a list of step counts");
    } else {
      Usage("unknown option " + flag);
    }
  }
  return o;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string Json(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream os;
  os.precision(9);
  os << value;
  return os.str();
}

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

raildyn::IntegratorOptions IntegratorFor(const Options& o) {
  raildyn::IntegratorOptions io;
  io.method = o.method;
  io.step = o.dt;  // fixed step, or the initial step of an adaptive method
  if (o.method == "cvode") io.linear_solver = "sparse";  // KLU: the dense solver is O(N^3)
  return io;
}

std::vector<raildyn::Sensor> Sensors(const raildyn::Model& model, int masses) {
  const std::string last = "mass_" + std::to_string(masses - 1);
  const std::string mid = "mass_" + std::to_string(masses / 2);
  return raildyn::ResolveSensors(model, {{"first_z", "coordinate", "mass_0.z", ""},
                                         {"last_z", "coordinate", last + ".z", ""},
                                         {"ground_spring_fz", "force", "spring_0", "fz"},
                                         {"mid_velocity_z", "velocity", mid + "_cg", "z"},
                                         {"last_acceleration_z", "acceleration", last + "_cg", "z"}});
}

struct RunResult {
  long steps = 0;
  double simulated_s = 0.0;
  double wall_s = 0.0;
  long samples = 0;
  double integrator_steps = 0.0;
  double rhs_evaluations = 0.0;
};

// One run of `steps` steps from the initial state, on a fresh integrator.
RunResult RunOnce(const std::shared_ptr<const raildyn::Model>& model, const Options& o, long steps) {
  raildyn::RunOptions run;
  run.t_end = static_cast<double>(steps) * o.dt;
  run.output_interval = static_cast<double>(o.output_every) * o.dt;
  run.chunk_size = 4096;
  run.progress_interval = 1e9;
  raildyn::Simulation sim(model, raildyn::MakeIntegrator(model, IntegratorFor(o)), Sensors(*model, o.masses), run);
  raildyn::State state = model->MakeState();
  state.v.setConstant(0.1);
  long delivered = 0;
  const auto discard = [&](const double*, const double*, int samples, int) { delivered += samples; };
  const auto t0 = Clock::now();
  const raildyn::RunSummary summary = sim.Run(state, discard, nullptr);
  RunResult r;
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.steps = steps;
  r.simulated_s = summary.t_reached - summary.t_start;
  r.samples = delivered;
  if (summary.statistics.count("steps")) r.integrator_steps = summary.statistics.at("steps");
  if (summary.statistics.count("rhs_evaluations")) r.rhs_evaluations = summary.statistics.at("rhs_evaluations");
  if (delivered != summary.samples) throw std::runtime_error("chunk callback saw fewer samples than were taken");
  return r;
}

std::shared_ptr<const raildyn::Model> BuildChain(int masses, double* build_s) {
  const auto t0 = Clock::now();
  raildyn::samples::ChainParams p;
  p.masses = masses;
  p.mass = 100.0;
  p.stiffness = 1e6;
  p.damping = 200.0;
  auto model = raildyn::samples::Chain(p);
  *build_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return model;
}

// Builds, warms up, runs; returns the JSON members of one run (without braces).
std::string Measure(const Options& o, long steps) {
  double build_s = 0.0;
  const auto model = BuildChain(o.masses, &build_s);
  // Warm-up: caches, allocator, first-touch of the workspace; a tenth of the run, at most 1000
  // steps, on its own integrator (the timed run starts again from the initial state).
  long warm = std::min<long>(1000, std::max<long>(steps / 10, o.output_every));
  warm = std::max<long>(o.output_every, warm / o.output_every * o.output_every);
  RunOnce(model, o, warm);
  const RunResult r = RunOnce(model, o, steps);
  std::ostringstream os;
  os << "\"steps\":" << r.steps << ",\"dt\":" << Json(o.dt) << ",\"simulated_s\":" << Json(r.simulated_s)
     << ",\"wall_s\":" << Json(r.wall_s) << ",\"steps_per_s\":" << Json(static_cast<double>(r.steps) / r.wall_s)
     << ",\"real_time_factor\":" << Json(r.wall_s / r.simulated_s) << ",\"peak_rss_mb\":" << Json(PeakRssMb())
     << ",\"samples\":" << r.samples << ",\"integrator_steps\":" << Json(r.integrator_steps)
     << ",\"rhs_evaluations\":" << Json(r.rhs_evaluations) << ",\"build_s\":" << Json(build_s)
     << ",\"warmup_steps\":" << warm;
  return os.str();
}

std::string Header(const Options& o, const std::string& name) {
  return "\"benchmark\":" + Quote(name) + ",\"masses\":" + std::to_string(o.masses) + ",\"method\":" + Quote(o.method) +
         ",\"output_every\":" + std::to_string(o.output_every) + ",\"channels\":5";
}

// Runs Measure in a child process so that each run has its own peak RSS.
std::string MeasureInChild(const Options& o, long steps) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    int code = 0;
    std::string text;
    try {
      text = Measure(o, steps);
    } catch (const std::exception& e) {
      text = std::string("error: ") + e.what();
      code = 1;
    }
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    close(fds[1]);
    _exit(code);
  }
  close(fds[1]);
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = read(fds[0], buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("run of " + std::to_string(steps) + " steps failed: " + text);
  return text;
}

double Member(const std::string& json, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const size_t at = json.find(pattern);
  return at == std::string::npos ? NAN : std::stod(json.substr(at + pattern.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = Parse(argc, argv);
  if (o.masses < 2) Usage("--masses must be at least 2");
  try {
    if (o.memory_scaling.empty()) {
      if (o.steps % o.output_every != 0) Usage("--steps must be a multiple of --output-every");
      const std::string run = Measure(o, o.steps);  // first, so that a failure prints no partial JSON
      std::cout << "{" << Header(o, "chain") << "," << run << "}" << std::endl;
      return 0;
    }
    std::vector<std::string> runs;
    for (long steps : o.memory_scaling) {
      if (steps % o.output_every != 0) Usage("--memory-scaling step counts must be multiples of --output-every");
      runs.push_back(MeasureInChild(o, steps));
    }
    const double first = Member(runs.front(), "peak_rss_mb"), last = Member(runs.back(), "peak_rss_mb");
    std::cout << "{" << Header(o, "chain_memory") << ",\"dt\":" << Json(o.dt) << ",\"runs\":[";
    for (size_t i = 0; i < runs.size(); ++i) std::cout << (i ? "," : "") << "{" << runs[i] << "}";
    std::cout << "],\"rss_growth_mb\":" << Json(last - first)
              << ",\"steps_ratio\":" << Json(static_cast<double>(o.memory_scaling.back()) /
                                               static_cast<double>(o.memory_scaling.front()))
              << "}" << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_chain: " << e.what() << "\n";
    return 1;
  }
}
