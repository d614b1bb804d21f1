// ns/sample of the app note's radius-a chain (angle_A, radius_b, radius_a from True_Head,
// heading, velocity and YawRate), side by side in one run on one core: the memory-bandwidth
// floor, fused C++ (libm cos; xsimd's vectorised cos for the best instruction set of the CPU,
// into outputs allocated once and into new outputs each run), mathchan on its two evaluation
// paths, and numpy when python3-numpy is installed.
//   expression_bench [samples=10000000] [repeats=5]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <new>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <sys/mman.h>
#include <sys/resource.h>

#include <fmt/format.h>

#include "fused_radius.hpp"
#include "mathchan/graph.hpp"
#include "one_core.hpp"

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

double system_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_stime.tv_usec) * 1e-6;
}

// The best wall time of `repeats` runs, and the kernel's time per run on average (page faults
// and the zeroing of new pages show there).
struct Timing {
  double best = 1e300;
  double system = 0.0;
};

Timing time_runs(int repeats, const std::function<void()>& run) {
  Timing timing;
  const double system_before = system_seconds();
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    timing.best =
        std::min(timing.best,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  timing.system = (system_seconds() - system_before) / repeats;
  return timing;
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

FusedRadiusArrays arrays(const Inputs& in, double* angle_a, double* radius_b, double* radius_a) {
  return {in.true_head.data(),
          in.heading.data(),
          in.speed.data(),
          in.yaw.data(),
          angle_a,
          radius_b,
          radius_a,
          in.speed.size()};
}

// An uninitialised array of doubles on transparent huge pages where the system has them.
class HugeArray {
 public:
  explicit HugeArray(std::size_t n) : bytes_(round_up(n * sizeof(double))) {
    data_ = static_cast<double*>(std::aligned_alloc(kHugePage, bytes_));
    if (data_ == nullptr) throw std::bad_alloc();
    (void)madvise(data_, bytes_, MADV_HUGEPAGE);
  }
  ~HugeArray() { std::free(data_); }
  HugeArray(const HugeArray&) = delete;
  HugeArray& operator=(const HugeArray&) = delete;
  double* data() { return data_; }

 private:
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static std::size_t round_up(std::size_t bytes) {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
  }
  std::size_t bytes_;
  double* data_ = nullptr;
};

bool has_avx2() { return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"); }

void fused_xsimd(const FusedRadiusArrays& a) {
  if (has_avx2()) {
    fused_avx2::radius_chain(a);
  } else {
    fused_baseline::radius_chain(a);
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
Timing mathchan_graph(const mathchan::Registry& registry, const mathchan::Dataset& log,
                      const std::vector<mathchan::ChannelFile>& files,
                      mathchan::EvaluationPath path, int repeats, double& checksum) {
  mathchan::GraphOptions options;
  options.path = path;
  return time_runs(repeats, [&] {
    mathchan::Graph graph(registry, log, files, options);
    const auto out = graph.evaluate({"angle_A", "radius_b", "radius_a"});
    checksum = (*out.at("radius_a"))[out.at("radius_a")->size() / 2];
  });
}

}  // namespace

int main(int argc, char** argv) {
  // One core for every contestant (muparser's bulk mode would otherwise use OpenMP threads).
  if (!run_on_one_core(argv, "expression_bench")) return 1;
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 10'000'000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const Inputs in = make_inputs(n);
  Outputs out(n);
  auto per_sample = [n](double seconds) { return seconds * 1e9 / static_cast<double>(n); };

  fmt::print("radius-a chain (angle_A, radius_b, radius_a), {} samples, best of {}, one core\n", n,
             repeats);
  fmt::print("{:<44} {:>10} {:>16}\n", "variant", "ns/sample", "of which kernel");
  auto row = [&](const std::string& name, const Timing& timing) {
    fmt::print("{:<44} {:>10.2f} {:>16.2f}\n", name, per_sample(timing.best),
               per_sample(timing.system));
    return per_sample(timing.best);
  };
  const double floor = row("bandwidth floor (4 reads, 3 writes)",
                           time_runs(repeats, [&] { bandwidth_floor(in, out); }));
  row("fused C++, libm cos", time_runs(repeats, [&] { fused_libm(in, out); }));
  const double reference = out.radius_a[n / 2];
  const std::string arch = has_avx2() ? "AVX2" : "baseline";
  const double fused =
      row(fmt::format("fused C++, xsimd cos ({})", arch), time_runs(repeats, [&] {
            fused_xsimd(arrays(in, out.angle_a.data(), out.radius_b.data(), out.radius_a.data()));
          }));
  // A program that makes three new channels needs three new arrays, as mathchan does: their
  // first touch (page faults, pages zeroed by the kernel) is part of the job. Like mathchan's,
  // they ask for transparent huge pages.
  const double fused_new =
      row(fmt::format("fused C++, xsimd cos ({}), new outputs", arch), time_runs(repeats, [&] {
            HugeArray a(n);
            HugeArray b(n);
            HugeArray c(n);
            fused_xsimd(arrays(in, a.data(), b.data(), c.data()));
            if (std::fabs(c.data()[n / 2] - reference) > 1e-9 * std::fabs(reference)) std::abort();
          }));

  const mathchan::Registry registry;
  const mathchan::Dataset log = make_log(in);
  const auto files = mathchan::load_channel_files(
      {std::string(MATHCHAN_SOURCE_DIR) + "/channels/racelogic_radius_of_turn.ch"});
  double checksum = 0.0;
  const double kernels =
      row("mathchan (graph, block kernels)",
          mathchan_graph(registry, log, files, mathchan::EvaluationPath::kBlockKernels, repeats,
                         checksum));
  const double check_kernels = checksum;
  row("muparser bulk (graph, muparser path)",
      mathchan_graph(registry, log, files, mathchan::EvaluationPath::kMuparser,
                     std::max(1, repeats / 2), checksum));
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
      fmt::print("{:<44} {:>10.2f} {:>16}\n", text.substr(0, tab), value, "-");
    }
    pclose(pipe);
  }
  fmt::print(
      "\nmathchan: {:.2f}x the bandwidth floor, {:.2f}x fused C++ ({:.2f}x with new "
      "outputs)",
      kernels / floor, kernels / fused, kernels / fused_new);
  if (numpy > 0.0) {
    fmt::print(", {:.2f}x faster than numpy\n", numpy / kernels);
  } else {
    fmt::print("; numpy not available\n");
  }
  return 0;
}
