// ns/sample of the app note's radius-a chain (angle_A, radius_b, radius_a from True_Head,
// heading, velocity and YawRate), side by side in one run on one core: the memory-bandwidth
// floor, fused C++ (libm cos and a vectorised cos), mathchan on its two evaluation paths, and
// numpy when python3-numpy is installed.
//   expression_bench [samples=10000000] [repeats=5] [reuse|fresh]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <malloc.h>

#include <fmt/format.h>
#include <xsimd/xsimd.hpp>

#include "mathchan/graph.hpp"

namespace {

constexpr double kDx = 3.8;
constexpr double kDy = 1.2;
constexpr double kC = 3.99;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Inputs {
  std::vector<double> true_head, heading, speed, yaw;
};

Inputs make_inputs(std::size_t n) {
  Inputs in;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(0.0, 360.0);
  std::uniform_real_distribution<double> slip(-3.0, 3.0);
  std::uniform_real_distribution<double> speed(10.0, 40.0);
  std::uniform_real_distribution<double> yaw(5.0, 30.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = angle(rng);
    in.true_head.push_back(t);
    in.heading.push_back(std::fmod(t - slip(rng) + 360.0, 360.0));
    in.speed.push_back(speed(rng));
    in.yaw.push_back(yaw(rng));
  }
  return in;
}

double best_seconds(int repeats, const std::function<void()>& run) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

struct Outputs {
  std::vector<double> angle_a, radius_b, radius_a;
  explicit Outputs(std::size_t n) : angle_a(n, 1.0), radius_b(n, 1.0), radius_a(n, 1.0) {}
};

// Reads the four inputs and writes the three outputs once: no arithmetic can go faster.
void bandwidth_floor(const Inputs& in, Outputs& out) {
  const std::size_t n = in.speed.size();
  for (std::size_t i = 0; i < n; ++i) {
    out.angle_a[i] = in.true_head[i] - in.heading[i];
    out.radius_b[i] = in.speed[i] + in.yaw[i];
    out.radius_a[i] = in.speed[i];
  }
}

void fused_libm(const Inputs& in, Outputs& out) {
  const std::size_t n = in.speed.size();
  const double k = 90.0 + std::atan(kDy / kDx) / kDeg;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = k - (in.true_head[i] - in.heading[i]);
    const double b = (in.speed[i] * 0.2777) / (in.yaw[i] * 0.0174);
    out.angle_a[i] = a;
    out.radius_b[i] = b;
    out.radius_a[i] = std::sqrt(kC * kC + b * b - 2.0 * kC * b * std::cos(a * kDeg));
  }
}

void fused_xsimd(const Inputs& in, Outputs& out) {
  using Batch = xsimd::batch<double>;
  const std::size_t n = in.speed.size();
  const double k = 90.0 + std::atan(kDy / kDx) / kDeg;
  std::size_t i = 0;
  for (; i + Batch::size <= n; i += Batch::size) {
    const Batch a = Batch(k) - (Batch::load_unaligned(&in.true_head[i]) -
                                Batch::load_unaligned(&in.heading[i]));
    const Batch b = (Batch::load_unaligned(&in.speed[i]) * Batch(0.2777)) /
                    (Batch::load_unaligned(&in.yaw[i]) * Batch(0.0174));
    a.store_unaligned(&out.angle_a[i]);
    b.store_unaligned(&out.radius_b[i]);
    xsimd::sqrt(Batch(kC * kC) + b * b - Batch(2.0 * kC) * b * xsimd::cos(a * Batch(kDeg)))
        .store_unaligned(&out.radius_a[i]);
  }
  for (; i < n; ++i) {
    const double a = k - (in.true_head[i] - in.heading[i]);
    const double b = (in.speed[i] * 0.2777) / (in.yaw[i] * 0.0174);
    out.angle_a[i] = a;
    out.radius_b[i] = b;
    out.radius_a[i] = std::sqrt(kC * kC + b * b - 2.0 * kC * b * std::cos(a * kDeg));
  }
}

mathchan::ChannelInfo info(const char* name, const char* unit, mathchan::SignConvention sign) {
  mathchan::ChannelInfo out;
  out.name = name;
  out.unit = unit;
  out.convention = sign;
  return out;
}

mathchan::Dataset make_log(const Inputs& in) {
  using mathchan::Channel;
  using mathchan::SignConvention;
  const auto time = mathchan::TimeBase::uniform(in.speed.size(), 100.0);
  mathchan::Dataset log;
  log.add(Channel::create(info("True_Head", "deg", SignConvention::kCompass), time, in.true_head));
  log.add(Channel::create(info("heading", "deg", SignConvention::kCompass), time, in.heading));
  log.add(Channel::create(info("velocity", "km/h", SignConvention::kNone), time, in.speed));
  log.add(
      Channel::create(info("YawRate", "deg/s", SignConvention::kClockwisePositive), time, in.yaw));
  return log;
}

// The whole job as `mathchan eval` runs it: build the graph, evaluate the three channels.
double mathchan_graph(const mathchan::Registry& registry, const mathchan::Dataset& log,
                      const std::vector<mathchan::ChannelFile>& files,
                      mathchan::EvaluationPath path, int repeats, double& checksum) {
  mathchan::GraphOptions options;
  options.path = path;
  return best_seconds(repeats, [&] {
    mathchan::Graph graph(registry, log, files, options);
    const auto out = graph.evaluate({"angle_A", "radius_b", "radius_a"});
    checksum = (*out.at("radius_a"))[out.at("radius_a")->size() / 2];
  });
}

}  // namespace

int main(int argc, char** argv) {
  // One core for every contestant (muparser's bulk mode would otherwise use OpenMP threads).
  setenv("OMP_NUM_THREADS", "1", 1);
  // Keep freed blocks in the heap, so that every variant writes into memory already mapped (as
  // the fused loops do) and the table compares arithmetic, not first-touch page faults.
  const bool reuse = !(argc > 3 && std::string(argv[3]) == "fresh");
  if (reuse) {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, -1);
  }
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 10'000'000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const Inputs in = make_inputs(n);
  Outputs out(n);
  auto per_sample = [n](double seconds) { return seconds * 1e9 / static_cast<double>(n); };

  fmt::print("radius-a chain (angle_A, radius_b, radius_a), {} samples, best of {}, {}\n", n,
             repeats, reuse ? "memory reused" : "fresh memory for every output");
  fmt::print("{:<38} {:>10}\n", "variant", "ns/sample");
  const double floor = per_sample(best_seconds(repeats, [&] { bandwidth_floor(in, out); }));
  fmt::print("{:<38} {:>10.2f}\n", "bandwidth floor (4 reads, 3 writes)", floor);
  fmt::print("{:<38} {:>10.2f}\n", "fused C++, libm cos",
             per_sample(best_seconds(repeats, [&] { fused_libm(in, out); })));
  const double reference = out.radius_a[n / 2];
  fmt::print("{:<38} {:>10.2f}\n", "fused C++, xsimd cos",
             per_sample(best_seconds(repeats, [&] { fused_xsimd(in, out); })));

  const mathchan::Registry registry;
  const mathchan::Dataset log = make_log(in);
  const auto files = mathchan::load_channel_files(
      {std::string(MATHCHAN_SOURCE_DIR) + "/channels/racelogic_radius_of_turn.ch"});
  double checksum = 0.0;
  const double kernels = per_sample(mathchan_graph(
      registry, log, files, mathchan::EvaluationPath::kBlockKernels, repeats, checksum));
  fmt::print("{:<38} {:>10.2f}\n", "mathchan (graph, block kernels)", kernels);
  const double check_kernels = checksum;
  const double bulk =
      per_sample(mathchan_graph(registry, log, files, mathchan::EvaluationPath::kMuparser,
                                std::max(1, repeats / 2), checksum));
  fmt::print("{:<38} {:>10.2f}\n", "muparser bulk (graph, muparser path)", bulk);
  if (std::fabs(check_kernels - reference) > 1e-9 * std::fabs(reference) ||
      std::fabs(checksum - reference) > 1e-9 * std::fabs(reference)) {
    fmt::print("MISMATCH: fused {} mathchan {} muparser {}\n", reference, check_kernels, checksum);
    return 1;
  }

  const std::string command = fmt::format("\"{}\" {} {} {} 2>/dev/null", MATHCHAN_PYTHON3,
                                          MATHCHAN_NUMPY_SCRIPT, n, repeats);
  double numpy = 0.0;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, pipe) != nullptr) {
      std::string text(line);
      const auto tab = text.find('\t');
      if (tab == std::string::npos) continue;
      const double value = std::strtod(text.c_str() + tab + 1, nullptr);
      if (text.substr(0, tab) == "numpy") numpy = value;
      fmt::print("{:<38} {:>10.2f}\n", text.substr(0, tab), value);
    }
    pclose(pipe);
  }
  if (numpy > 0.0) {
    fmt::print("\nmathchan is {:.1f}x faster than numpy and {:.1f}x the bandwidth floor\n",
               numpy / kernels, kernels / floor);
  } else {
    fmt::print("\n(numpy not available) mathchan is {:.1f}x the bandwidth floor\n",
               kernels / floor);
  }
  return 0;
}
