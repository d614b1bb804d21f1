// Throughput of the heavy signal kernels and operators in samples per second, each beside a
// plain C++ loop that computes the same numbers with nothing but the inner loop (no segments,
// no NaN handling, no edges). tests/bench/signal_bench_scipy.py runs the same data through
// scipy/numpy and prints the ratios.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "mathchan/registry.hpp"
#include "signal/register_signal.hpp"
#include "signal/signal_kernels.hpp"

namespace {

namespace sig = mathchan::signal;

// The numerics.json signal, longer: fs = 100 Hz, x = sin(2π t) + 0.5 sin(2π 20 t) + 0.2 t.
struct Data {
  std::vector<double> t;
  std::vector<double> x;
  std::vector<double> query;  // half a step later, for resampling
};

const Data& data(std::size_t n) {
  static std::map<std::size_t, Data> cache;
  auto [it, fresh] = cache.try_emplace(n);
  if (fresh) {
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / 100.0;
      it->second.t.push_back(t);
      it->second.x.push_back(std::sin(2 * std::numbers::pi * t) +
                             0.5 * std::sin(2 * std::numbers::pi * 20 * t) + 0.2 * t);
      it->second.query.push_back(t + 0.005);
    }
  }
  return it->second;
}

std::size_t size_of(const benchmark::State& state) {
  return static_cast<std::size_t>(state.range(0));
}

void finish(benchmark::State& state) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
}

const mathchan::Registry& registry() {
  static const mathchan::Registry r = [] {
    mathchan::Registry reg;
    mathchan::register_signal(reg);
    return reg;
  }();
  return r;
}

mathchan::ChannelPtr channel(std::size_t n) {
  const Data& d = data(n);
  mathchan::ChannelInfo info;
  info.name = std::string("x");
  info.unit = std::string("m");
  return mathchan::Channel::create(info, mathchan::TimeBase::create(d.t), d.x);
}

// filtfilt, Butterworth order 4 at 5 Hz of 100 Hz, scipy padding.
void FiltfiltKernel(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const auto f = sig::butter(4, 0.1, sig::FilterType::kLowpass);
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    sig::filtfilt(f, d.x, 15, y);
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void FiltfiltPlainLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  const auto f = sig::butter(4, 0.1, sig::FilterType::kLowpass);
  const auto zi = sig::lfilter_zi(f);
  const std::size_t n = d.x.size();
  const std::size_t pad = 15;
  std::vector<double> ext(n + 2 * pad);
  double b[5];
  double a[5];
  for (int k = 0; k < 5; ++k) {
    b[k] = f.b[static_cast<std::size_t>(k)];
    a[k] = f.a[static_cast<std::size_t>(k)];
  }
  const auto pass = [&](std::vector<double>& v) {
    double z[4];
    for (int k = 0; k < 4; ++k) z[k] = zi[static_cast<std::size_t>(k)] * v[0];
    for (double& s : v) {
      const double xi = s;
      const double yi = z[0] + b[0] * xi;
      z[0] = z[1] + b[1] * xi - a[1] * yi;
      z[1] = z[2] + b[2] * xi - a[2] * yi;
      z[2] = z[3] + b[3] * xi - a[3] * yi;
      z[3] = b[4] * xi - a[4] * yi;
      s = yi;
    }
  };
  for (auto _ : state) {
    for (std::size_t i = 0; i < pad; ++i) ext[i] = 2 * d.x[0] - d.x[pad - i];
    std::copy(d.x.begin(), d.x.end(), ext.begin() + static_cast<std::ptrdiff_t>(pad));
    for (std::size_t i = 0; i < pad; ++i) ext[pad + n + i] = 2 * d.x[n - 1] - d.x[n - 2 - i];
    pass(ext);
    std::reverse(ext.begin(), ext.end());
    pass(ext);
    benchmark::DoNotOptimize(ext.data());
  }
  finish(state);
}

void FiltfiltOperator(benchmark::State& state) {
  const auto x = channel(size_of(state));
  for (auto _ : state) {
    auto r = registry().call("lowpass", {x}, {{"cutoff", 5.0}});
    benchmark::DoNotOptimize(r.channels[0]->values().data());
  }
  finish(state);
}

// Savitzky–Golay smoothing, window 11, order 3.
void SavgolKernel(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    sig::savgol_uniform(d.x, 11, 3, 0, 0.01, y);
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void SavgolPlainLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  // The window-11 cubic smoothing weights (-36, 9, 44, 69, 84, 89, 84, 69, 44, 9, -36) / 429.
  const double c[11] = {-36, 9, 44, 69, 84, 89, 84, 69, 44, 9, -36};
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    for (std::size_t i = 5; i + 5 < d.x.size(); ++i) {
      double s = 0.0;
      for (std::size_t j = 0; j < 11; ++j) s += c[j] * d.x[i - 5 + j];
      y[i] = s / 429.0;
    }
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void SavgolOperator(benchmark::State& state) {
  const auto x = channel(size_of(state));
  for (auto _ : state) {
    auto r = registry().call("savgol", {x});
    benchmark::DoNotOptimize(r.channels[0]->values().data());
  }
  finish(state);
}

// numpy.gradient on the channel's own times.
void DerivativeKernel(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    sig::gradient(d.t, d.x, y);
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void DerivativePlainLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    for (std::size_t i = 1; i + 1 < d.x.size(); ++i) {
      y[i] = (d.x[i + 1] - d.x[i - 1]) / (d.t[i + 1] - d.t[i - 1]);
    }
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void DerivativeOperator(benchmark::State& state) {
  const auto x = channel(size_of(state));
  for (auto _ : state) {
    auto r = registry().call("derivative", {x});
    benchmark::DoNotOptimize(r.channels[0]->values().data());
  }
  finish(state);
}

// Linear resampling onto times half a step later.
void ResampleKernel(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    sig::resample(d.t, d.x, d.query, sig::Interpolation::kLinear, 0.05, 360.0, y);
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void ResamplePlainLoop(benchmark::State& state) {
  const Data& d = data(size_of(state));
  std::vector<double> y(d.x.size());
  for (auto _ : state) {
    std::size_t j = 0;
    for (std::size_t q = 0; q + 1 < d.query.size(); ++q) {
      while (d.t[j + 1] < d.query[q]) ++j;
      const double w = (d.query[q] - d.t[j]) / (d.t[j + 1] - d.t[j]);
      y[q] = d.x[j] + w * (d.x[j + 1] - d.x[j]);
    }
    benchmark::DoNotOptimize(y.data());
  }
  finish(state);
}

void ResampleOperator(benchmark::State& state) {
  const auto x = channel(size_of(state));
  const Data& d = data(size_of(state));
  mathchan::ChannelInfo info;
  info.name = std::string("ref");
  const auto ref = mathchan::Channel::create(info, mathchan::TimeBase::create(d.query), d.x);
  for (auto _ : state) {
    auto r = registry().call("resample", {x, ref});
    benchmark::DoNotOptimize(r.channels[0]->values().data());
  }
  finish(state);
}

constexpr std::int64_t kSamples = 1 << 20;

}  // namespace

BENCHMARK(FiltfiltKernel)->Arg(kSamples);
BENCHMARK(FiltfiltPlainLoop)->Arg(kSamples);
BENCHMARK(FiltfiltOperator)->Arg(kSamples);
BENCHMARK(SavgolKernel)->Arg(kSamples);
BENCHMARK(SavgolPlainLoop)->Arg(kSamples);
BENCHMARK(SavgolOperator)->Arg(kSamples);
BENCHMARK(DerivativeKernel)->Arg(kSamples);
BENCHMARK(DerivativePlainLoop)->Arg(kSamples);
BENCHMARK(DerivativeOperator)->Arg(kSamples);
BENCHMARK(ResampleKernel)->Arg(kSamples);
BENCHMARK(ResamplePlainLoop)->Arg(kSamples);
BENCHMARK(ResampleOperator)->Arg(kSamples);

BENCHMARK_MAIN();
