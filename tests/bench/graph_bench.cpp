// ns/sample of expression evaluation and of the graph evaluation of the radius channel sets, on
// one core: the app note's radius a on both evaluation paths beside the same formula as a fused
// C++ loop, the app note's three channels evaluated together, and the job `mathchan eval` does
// for channels/racelogic_radius_of_turn.ch and channels/radius_of_turn.ch. Every benchmark
// checks its result once against a direct C++ computation of the same formula and aborts on a
// mismatch, so a wrong engine cannot report a good time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mathchan/expression.hpp"
#include "mathchan/graph.hpp"
#include "one_core.hpp"
#include "signal/register_signal.hpp"
#include "vehicle/register_vehicle.hpp"

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDx = 3.8;
constexpr double kDy = 1.2;
constexpr double kC = 3.99;
constexpr double kRateHz = 100.0;
constexpr double kTolerance = 1e-9;

double wrap360(double x) {
  double r = std::fmod(x, 360.0);
  if (r < 0.0) r += 360.0;
  return r >= 360.0 ? 0.0 : r;
}

double wrap180(double x) {
  const double r = wrap360(x);
  return r >= 180.0 ? r - 360.0 : r;
}

// The app note's three formulas, sample by sample.
double angle_a_of(double true_head, double heading) {
  return 90.0 - (true_head - heading) + std::atan(kDy / kDx) / kDeg;
}
double radius_b_of(double speed, double yaw_rate) { return (speed * 0.2777) / (yaw_rate * 0.0174); }
double radius_a_of(double angle_a, double radius_b) {
  return std::sqrt(kC * kC + radius_b * radius_b - 2.0 * kC * radius_b * std::cos(angle_a * kDeg));
}

// channels/radius_of_turn.ch: V in m/s, r and the sideslip True_Head - heading in ISO signs
// (VBOX's YawRate is clockwise positive), radii signed + for a left turn.
struct TurnRadii {
  double reference;
  double point;
};

TurnRadii turn_radii_of(double speed_kmh, double yaw_rate_cw, double true_head, double heading) {
  const double v = speed_kmh / 3.6;
  const double r = -yaw_rate_cw * kDeg;
  const double beta = wrap180(true_head - heading) * kDeg;
  const double radius = v / r;
  const double point = std::hypot(radius * std::sin(beta) + kDx, radius * std::cos(beta) - kDy);
  return {1.0 / (r / v), std::copysign(point, radius)};
}

mathchan::ChannelInfo info(const char* name, const char* unit, mathchan::SignConvention sign) {
  mathchan::ChannelInfo out;
  out.name = name;
  out.unit = unit;
  out.convention = sign;
  return out;
}

// A drive at 100 Hz on a curve that changes slowly: speed 10-40 km/h, yaw rate 5-30 deg/s
// clockwise, True_Head its integral (compass, 0..360, so it crosses north every 12-72 s), heading
// True_Head minus a sideslip of up to 3 deg, as a VBOX logs them. Beside the log, the outputs of
// both channel files computed in plain C++.
struct Data {
  mathchan::Dataset log;
  std::span<const double> true_head, heading, speed, yaw_rate;
  std::vector<double> angle_a, radius_b, radius_a;
  std::vector<double> radius_ref, radius_poi;
};

const Data& data(std::size_t n) {
  static std::map<std::size_t, Data> cache;
  auto [it, fresh] = cache.try_emplace(n);
  Data& d = it->second;
  if (!fresh) return d;
  using mathchan::SignConvention;
  constexpr double kYawPeriod = 23.0;
  const double yaw_omega = 2.0 * std::numbers::pi / kYawPeriod;
  std::vector<double> true_head(n), heading(n), speed(n), yaw_rate(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kRateHz;
    yaw_rate[i] = 17.5 + 12.5 * std::sin(yaw_omega * t);
    const double yaw_angle = 40.0 + 17.5 * t + 12.5 / yaw_omega * (1.0 - std::cos(yaw_omega * t));
    const double sideslip = 3.0 * std::sin(2.0 * std::numbers::pi * t / 11.0);
    true_head[i] = wrap360(yaw_angle);
    heading[i] = wrap360(yaw_angle - sideslip);
    speed[i] = 25.0 + 15.0 * std::sin(2.0 * std::numbers::pi * t / 37.0 + 0.5);
  }
  const auto time = mathchan::TimeBase::uniform(n, kRateHz);
  using mathchan::Channel;
  d.log.add(Channel::create(info("True_Head", "deg", SignConvention::kCompass), time,
                            std::move(true_head)));
  d.log.add(
      Channel::create(info("heading", "deg", SignConvention::kCompass), time, std::move(heading)));
  d.log.add(
      Channel::create(info("velocity", "km/h", SignConvention::kNone), time, std::move(speed)));
  d.log.add(Channel::create(info("YawRate", "deg/s", SignConvention::kClockwisePositive), time,
                            std::move(yaw_rate)));
  d.true_head = d.log.at("True_Head")->values();
  d.heading = d.log.at("heading")->values();
  d.speed = d.log.at("velocity")->values();
  d.yaw_rate = d.log.at("YawRate")->values();
  d.angle_a.resize(n);
  d.radius_b.resize(n);
  d.radius_a.resize(n);
  d.radius_ref.resize(n);
  d.radius_poi.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    d.angle_a[i] = angle_a_of(d.true_head[i], d.heading[i]);
    d.radius_b[i] = radius_b_of(d.speed[i], d.yaw_rate[i]);
    d.radius_a[i] = radius_a_of(d.angle_a[i], d.radius_b[i]);
    const TurnRadii radii = turn_radii_of(d.speed[i], d.yaw_rate[i], d.true_head[i], d.heading[i]);
    d.radius_ref[i] = radii.reference;
    d.radius_poi[i] = radii.point;
  }
  return d;
}

std::size_t size_of(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0));
}

// True the first time a benchmark runs at this size (Google Benchmark enters it several times).
bool first_run(const char* benchmark_name, const benchmark::State& state) {
  static std::set<std::pair<std::string, std::int64_t>> done;
  return done.emplace(benchmark_name, state.range(0)).second;
}

void check(const char* benchmark_name, const char* what, std::span<const double> got,
           const std::vector<double>& want) {
  if (got.size() != want.size()) {
    std::fprintf(stderr, "graph_bench: %s: '%s' has %zu samples, expected %zu\n", benchmark_name,
                 what, got.size(), want.size());
    std::abort();
  }
  for (std::size_t i = 0; i < want.size(); ++i) {
    if (!(std::fabs(got[i] - want[i]) <= kTolerance * std::fabs(want[i]))) {
      std::fprintf(stderr,
                   "graph_bench: %s: '%s' sample %zu is %.17g, the C++ formula gives %.17g "
                   "(relative difference above %g); the timing would be of a wrong result\n",
                   benchmark_name, what, i, got[i], want[i], kTolerance);
      std::abort();
    }
  }
}

// Threads of this process: muparser's bulk mode is OpenMP, and every contestant gets one core.
std::size_t thread_count() {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/task"))
    ++count;
  return count;
}

void finish(benchmark::State& state) {
  const std::int64_t n = state.range(0);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * n);
  state.counters["ns/sample"] = benchmark::Counter(
      static_cast<double>(n) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

const mathchan::Registry& registry() {
  static const mathchan::Registry r = [] {
    mathchan::Registry reg;
    mathchan::register_signal(reg);
    mathchan::register_vehicle(reg);
    return reg;
  }();
  return r;
}

mathchan::Expression vbox_expression(const char* text,
                                     std::map<std::string, double, std::less<>> constants,
                                     std::map<std::string, std::string, std::less<>> aliases) {
  mathchan::ExpressionOptions options;
  options.dialect = mathchan::Dialect::kVbox;
  options.constants = std::move(constants);
  options.aliases = std::move(aliases);
  return mathchan::Expression(text, std::move(options));
}

// The app note's channels as racelogic_radius_of_turn.ch writes them.
struct AppNote {
  mathchan::Expression angle_a =
      vbox_expression("90-(YK-D)+ARCTAN(dy/dx)", {{"dx", kDx}, {"dy", kDy}},
                      {{"YK", "True_Head"}, {"D", "heading"}});
  mathchan::Expression radius_b =
      vbox_expression("((C*0.2777)/(YQ*0.0174))", {}, {{"C", "velocity"}, {"YQ", "YawRate"}});
  mathchan::Expression radius_a = vbox_expression("SQRT((c^2)+(YY^2)-2*c*YY*cos(YX))", {{"c", kC}},
                                                  {{"YY", "radius_b"}, {"YX", "angle_A"}});
};

const AppNote& app_note() {
  static const AppNote expressions;
  return expressions;
}

std::span<const double> array_of(const Data& d, const std::string& channel) {
  if (channel == "True_Head") return d.true_head;
  if (channel == "heading") return d.heading;
  if (channel == "velocity") return d.speed;
  if (channel == "YawRate") return d.yaw_rate;
  if (channel == "angle_A") return d.angle_a;
  if (channel == "radius_b") return d.radius_b;
  std::fprintf(stderr, "graph_bench: no array for channel '%s'\n", channel.c_str());
  std::abort();
}

// The arrays for an expression's variables, in the order it takes them.
std::vector<std::span<const double>> variables_of(const mathchan::Expression& e, const Data& d) {
  std::vector<std::span<const double>> out;
  for (const auto& reference : e.references()) out.push_back(array_of(d, reference.channel));
  return out;
}

// radius_a = SQRT((c^2)+(YY^2)-2*c*YY*cos(YX)) over the arrays YX = angle_A, YY = radius_b.
void radius_a_loop(std::span<const double> angle_a, std::span<const double> radius_b, double* out) {
  for (std::size_t i = 0; i < angle_a.size(); ++i) out[i] = radius_a_of(angle_a[i], radius_b[i]);
}

void ExpressionFusedLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const std::size_t n = d.angle_a.size();
  if (first_run(__func__, state)) {
    const auto out = std::make_unique_for_overwrite<double[]>(n);
    radius_a_loop(d.angle_a, d.radius_b, out.get());
    check(__func__, "radius_a", {out.get(), n}, d.radius_a);
  }
  for (auto _ : state) {
    const auto out = std::make_unique_for_overwrite<double[]>(n);
    radius_a_loop(d.angle_a, d.radius_b, out.get());
    benchmark::DoNotOptimize(out.get());
    benchmark::ClobberMemory();
  }
  finish(state);
}

void ExpressionFusedLoopPreallocated(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> out(d.angle_a.size());
  radius_a_loop(d.angle_a, d.radius_b, out.data());
  if (first_run(__func__, state)) check(__func__, "radius_a", out, d.radius_a);
  for (auto _ : state) {
    radius_a_loop(d.angle_a, d.radius_b, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  finish(state);
}

void expression_path(benchmark::State& state, const char* name, mathchan::EvaluationPath path) {
  const Data& d = data(size_of(state));
  const mathchan::Expression& e = app_note().radius_a;
  const auto variables = variables_of(e, d);
  const std::size_t n = d.angle_a.size();
  if (first_run(name, state)) {
    check(name, "radius_a", e.evaluate(variables, n, path), d.radius_a);
    if (thread_count() != 1) {
      std::fprintf(stderr, "graph_bench: %s ran on %zu threads, expected one\n", name,
                   thread_count());
      std::abort();
    }
  }
  for (auto _ : state) {
    const auto out = e.evaluate(variables, n, path);
    benchmark::DoNotOptimize(out.data());
  }
  finish(state);
}

void ExpressionBlockKernels(benchmark::State& state) {
  expression_path(state, __func__, mathchan::EvaluationPath::kBlockKernels);
}

void ExpressionMuparser(benchmark::State& state) {
  expression_path(state, __func__, mathchan::EvaluationPath::kMuparser);
}

// angle_A, radius_b and radius_a from the four logged channels, three new arrays.
void ChainFusedLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const std::size_t n = d.speed.size();
  const auto run = [&](double* a, double* b, double* r) {
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = angle_a_of(d.true_head[i], d.heading[i]);
      b[i] = radius_b_of(d.speed[i], d.yaw_rate[i]);
      r[i] = radius_a_of(a[i], b[i]);
    }
  };
  if (first_run(__func__, state)) {
    const auto a = std::make_unique_for_overwrite<double[]>(n);
    const auto b = std::make_unique_for_overwrite<double[]>(n);
    const auto r = std::make_unique_for_overwrite<double[]>(n);
    run(a.get(), b.get(), r.get());
    check(__func__, "angle_A", {a.get(), n}, d.angle_a);
    check(__func__, "radius_b", {b.get(), n}, d.radius_b);
    check(__func__, "radius_a", {r.get(), n}, d.radius_a);
  }
  for (auto _ : state) {
    const auto a = std::make_unique_for_overwrite<double[]>(n);
    const auto b = std::make_unique_for_overwrite<double[]>(n);
    const auto r = std::make_unique_for_overwrite<double[]>(n);
    run(a.get(), b.get(), r.get());
    benchmark::DoNotOptimize(r.get());
    benchmark::ClobberMemory();
  }
  finish(state);
}

void ChainTogether(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const AppNote& e = app_note();
  const std::vector<const mathchan::Expression*> chain{&e.angle_a, &e.radius_b, &e.radius_a};
  std::vector<mathchan::ExpressionTask> tasks;
  for (const mathchan::Expression* expression : chain) {
    mathchan::ExpressionTask task;
    task.expression = expression;
    for (const auto& reference : expression->references()) {
      mathchan::TaskInput input;
      if (reference.channel == "angle_A") {
        input.task = std::size_t{0};
      } else if (reference.channel == "radius_b") {
        input.task = std::size_t{1};
      } else {
        input.samples = array_of(d, reference.channel);
      }
      task.inputs.push_back(input);
    }
    tasks.push_back(std::move(task));
  }
  const std::size_t n = d.speed.size();
  if (first_run(__func__, state)) {
    const auto out = mathchan::evaluate_together(tasks, n);
    check(__func__, "angle_A", out.at(0), d.angle_a);
    check(__func__, "radius_b", out.at(1), d.radius_b);
    check(__func__, "radius_a", out.at(2), d.radius_a);
  }
  for (auto _ : state) {
    const auto out = mathchan::evaluate_together(tasks, n);
    benchmark::DoNotOptimize(out.back().data());
  }
  finish(state);
}

std::vector<mathchan::ChannelFile> channel_file(const char* name) {
  return mathchan::load_channel_files({std::string(MATHCHAN_SOURCE_DIR) + "/channels/" + name});
}

// As `mathchan eval LOG -c FILE` does it after loading: build the graph, evaluate the channels.
void graph_job(benchmark::State& state, const char* name, const char* file,
               const std::vector<std::pair<std::string, const std::vector<double>*>>& expected) {
  const Data& d = data(size_of(state));
  const auto files = channel_file(file);
  std::vector<std::string> outputs;
  for (const auto& [channel, values] : expected) outputs.push_back(channel);
  if (first_run(name, state)) {
    mathchan::Graph graph(registry(), d.log, files);
    const mathchan::Dataset out = graph.evaluate(outputs);
    for (const auto& [channel, values] : expected) {
      check(name, channel.c_str(), out.at(channel)->values(), *values);
    }
  }
  for (auto _ : state) {
    mathchan::Graph graph(registry(), d.log, files);
    const mathchan::Dataset out = graph.evaluate(outputs);
    benchmark::DoNotOptimize(out.at(outputs.back())->values().data());
  }
  finish(state);
}

void GraphRacelogicRadius(benchmark::State& state) {
  const Data& d = data(size_of(state));
  graph_job(state, __func__, "racelogic_radius_of_turn.ch",
            {{"angle_A", &d.angle_a}, {"radius_b", &d.radius_b}, {"radius_a", &d.radius_a}});
}

// radius_of_turn.ch's two channels in plain C++, two new arrays.
void RadiusOfTurnFusedLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const std::size_t n = d.speed.size();
  const auto run = [&](double* reference, double* point) {
    for (std::size_t i = 0; i < n; ++i) {
      const TurnRadii radii =
          turn_radii_of(d.speed[i], d.yaw_rate[i], d.true_head[i], d.heading[i]);
      reference[i] = radii.reference;
      point[i] = radii.point;
    }
  };
  if (first_run(__func__, state)) {
    const auto reference = std::make_unique_for_overwrite<double[]>(n);
    const auto point = std::make_unique_for_overwrite<double[]>(n);
    run(reference.get(), point.get());
    check(__func__, "radius_ref", {reference.get(), n}, d.radius_ref);
    check(__func__, "radius_poi", {point.get(), n}, d.radius_poi);
  }
  for (auto _ : state) {
    const auto reference = std::make_unique_for_overwrite<double[]>(n);
    const auto point = std::make_unique_for_overwrite<double[]>(n);
    run(reference.get(), point.get());
    benchmark::DoNotOptimize(point.get());
    benchmark::ClobberMemory();
  }
  finish(state);
}

void GraphRadiusOfTurn(benchmark::State& state) {
  const Data& d = data(size_of(state));
  graph_job(state, __func__, "radius_of_turn.ch",
            {{"radius_ref", &d.radius_ref}, {"radius_poi", &d.radius_poi}});
}

void sizes(benchmark::internal::Benchmark* b) {
  b->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(ExpressionFusedLoopPreallocated)->Apply(sizes);
BENCHMARK(ExpressionFusedLoop)->Apply(sizes);
BENCHMARK(ExpressionBlockKernels)->Apply(sizes);
BENCHMARK(ExpressionMuparser)->Apply(sizes);
BENCHMARK(ChainFusedLoop)->Apply(sizes);
BENCHMARK(ChainTogether)->Apply(sizes);
BENCHMARK(GraphRacelogicRadius)->Apply(sizes);
BENCHMARK(RadiusOfTurnFusedLoop)->Apply(sizes);
BENCHMARK(GraphRadiusOfTurn)->Apply(sizes);

int main(int argc, char** argv) {
  if (!run_on_one_core(argv, "graph_bench")) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
