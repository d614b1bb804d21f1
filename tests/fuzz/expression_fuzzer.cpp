// Expression compilation and evaluation on arbitrary text. The first byte chooses the dialect
// (bit 0) and the evaluation path (bits 1-2: auto, block kernels, muparser); the rest is the
// expression. An expression that compiles has its units checked and is evaluated over arrays
// holding NaN, infinities, zeros and both signs; when the block kernels understand it, they
// must give the numbers muparser gives: within 8 ulp (docs: bit for bit) unless the expression
// calls sin or cos, whose vector kernels differ from libm by up to 2 ulp. Composed, such a
// difference is amplified by whatever follows (cos(sin(x) * 1e3)), so those expressions are
// only evaluated on both paths; the 2 ulp of each function are checked by the unit test
// Expression.VectorisedSineAndCosineStayWithinTwoUlpOfLibm. Only mathchan::Error may come out.

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "mathchan/error.hpp"
#include "mathchan/expression.hpp"
#include "sample_log.hpp"

namespace {

bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (a == b) return true;
  if (std::isinf(a) || std::isinf(b)) return false;
  return std::fabs(a - b) <= 8.0 * 2.220446049250313e-16 * std::max(std::fabs(a), std::fabs(b));
}

// sin and cos (and their VBOX degree versions) have vector kernels within 2 ulp of libm; every
// other function and operator gives muparser's bits. Over-matching (asin, cosh) only skips a
// comparison.
bool calls_sin_or_cos(const mathchan::Expression& e) {
  std::string text = e.compiled_text();
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text.find("sin") != std::string::npos || text.find("cos") != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  mathchan::ExpressionOptions options;
  options.dialect = (data[0] & 1) != 0 ? mathchan::Dialect::kVbox : mathchan::Dialect::kStandard;
  options.constants = {{"k", 2.5}, {"dx", -1.0}};
  options.aliases = {{"YK", "yaw"}, {"VEL", "speed"}};
  options.is_operator = [](std::string_view name) {
    return mathchan::fuzz::builtin_registry().find(std::string(name)) != nullptr;
  };
  options.location = {"fuzz.ch", 1, 1};
  constexpr mathchan::EvaluationPath kPaths[] = {
      mathchan::EvaluationPath::kAuto, mathchan::EvaluationPath::kBlockKernels,
      mathchan::EvaluationPath::kMuparser, mathchan::EvaluationPath::kAuto};
  const mathchan::EvaluationPath path = kPaths[(data[0] >> 1) & 3];
  try {
    const mathchan::Expression e(std::string(mathchan::fuzz::as_text(data + 1, size - 1)), options);
    const char* const kUnits[] = {"km/h", "deg/s", "m", "", "g"};
    std::vector<std::string> units;
    std::vector<std::vector<double>> columns;
    for (std::size_t i = 0; i < e.variables().size(); ++i) {
      units.emplace_back(kUnits[i % 5]);
      columns.push_back(mathchan::fuzz::sample_values(1.0 + static_cast<double>(i)));
    }
    (void)e.check_units(units);
    std::vector<std::span<const double>> spans(columns.begin(), columns.end());
    const std::size_t n = columns.empty() ? 32 : columns.front().size();
    const auto values = e.evaluate(spans, n, path);
    if (e.has_block_kernels()) {
      const auto kernels = e.evaluate(spans, n, mathchan::EvaluationPath::kBlockKernels);
      const auto reference = e.evaluate(spans, n, mathchan::EvaluationPath::kMuparser);
      if (kernels.size() != n || reference.size() != n) std::abort();
      for (std::size_t i = 0; i < n && !calls_sin_or_cos(e); ++i) {
        if (!same(kernels[i], reference[i])) {
          std::fprintf(stderr, "'%s': sample %zu: block kernels %.17g, muparser %.17g\n",
                       e.text().c_str(), i, kernels[i], reference[i]);
          std::abort();
        }
      }
    }
    if (values.size() != n) std::abort();
  } catch (const mathchan::Error&) {
  }
  return 0;
}
