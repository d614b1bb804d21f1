// .vbo load speed on a generated VBO-like file: 20 columns in the fixed-width styles VBOX
// writes. Size from MATHCHAN_BENCH_MB (default 64). Reports MB/s of file text per thread count
// and the peak resident memory against 8 bytes x rows x columns.
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "mathchan/log_io.hpp"

namespace {

struct Generated {
  std::string path;
  std::size_t bytes = 0;
  std::size_t rows = 0;
  std::size_t columns = 20;
};

std::size_t target_bytes() {
  const char* mb = std::getenv("MATHCHAN_BENCH_MB");
  return static_cast<std::size_t>(mb != nullptr ? std::atof(mb) : 64.0) << 20;
}

// Writes the file once per process (in blocks, so the generator holds no copy of it).
const Generated& generated() {
  static const Generated file = [] {
    Generated g;
    g.path =
        (std::filesystem::temp_directory_path() / fmt::format("mathchan-bench-{}.vbo", ::getpid()))
            .string();
    std::ofstream out(g.path, std::ios::binary);
    out << "File created on 01/03/2016 @ 14:26\r\n\r\n[header]\r\nsatellites\r\ntime\r\n"
           "latitude\r\nlongitude\r\nvelocity kmh\r\nheading\r\nheight\r\n"
           "vertical velocity m/s\r\nlong accel g\r\nlat accel g\r\n";
    for (int i = 0; i < 10; ++i) out << fmt::format("Channel_{}\r\n", i);
    out << "\r\n[channel units]\r\n";
    for (int i = 0; i < 10; ++i) out << "g\r\n";
    out << "\r\n[column names]\r\nsats time lat long velocity heading height vert-vel "
           "Longacc Latacc";
    for (int i = 0; i < 10; ++i) out << fmt::format(" Channel_{}", i);
    out << "\r\n\r\n[data]\r\n";
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::string block;
    const std::size_t want = target_bytes();
    double tod = 10 * 3600.0;
    while (g.bytes < want) {
      block.clear();
      for (int r = 0; r < 4096; ++r) {
        tod += 0.01;
        const auto whole = static_cast<long>(tod);
        const double frac = tod - static_cast<double>(whole);
        block += fmt::format(
            "{:03} {:02}{:02}{:02}.{:02} {:+013.8f} {:+013.8f} {:07.3f} {:06.2f} {:+09.2f} "
            "{:+08.2f} {:+08.2f} {:+08.2f}",
            12, whole / 3600, (whole / 60) % 60, whole % 60,
            static_cast<int>(frac * 100.0 + 0.5) % 100, 3141.68909263 + u(rng) * 0.01,
            99.51333601 + u(rng) * 0.01, 50.0 + 50.0 * u(rng), 180.0 + 179.0 * u(rng),
            181.5 + u(rng), u(rng), u(rng), u(rng));
        for (int c = 0; c < 10; ++c) block += fmt::format(" {:+.6E}", u(rng) * 1e-2);
        block += "\r\n";
        ++g.rows;
      }
      out << block;
      g.bytes += block.size();
    }
    out.close();
    g.bytes = std::filesystem::file_size(g.path);
    return g;
  }();
  return file;
}

void LoadVbo(benchmark::State& state) {
  const Generated& g = generated();
  mathchan::ReadOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  std::size_t samples = 0;
  for (auto _ : state) {
    const mathchan::Dataset d = mathchan::read_log(g.path, options);
    samples = d.channels().front()->size();
    benchmark::DoNotOptimize(samples);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(g.bytes));
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  const double values_mb = 8.0 * static_cast<double>(g.rows * g.columns) / (1 << 20);
  state.counters["file_MB"] = static_cast<double>(g.bytes) / (1 << 20);
  state.counters["values_MB"] = values_mb;
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
  state.counters["rows"] = static_cast<double>(samples);
}

BENCHMARK(LoadVbo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::remove(generated().path.c_str());
  return 0;
}
