#include "block_program.hpp"

#include "huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

namespace mathchan::detail {

namespace {

// Samples per block. Small blocks keep every stack slot of every program of a run_together()
// in L1 and interleave the input streams finely, so the computation of one block overlaps the
// loads of the next (measured on the radius-a chain: 64 samples 9.5 ns/sample, 512 samples 12).
constexpr std::size_t kBlock = 64;
// Inputs are prefetched this many samples (8 KiB) ahead of the block being computed.
constexpr std::size_t kPrefetchDistance = 1024;
constexpr std::size_t kDoublesPerLine = 64 / sizeof(double);

const FunctionDef* find_function(mu::generic_callable_type cb, Dialect dialect) {
  const auto raw = reinterpret_cast<void (*)()>(cb._pRawFun);
  if (cb._pUserData != nullptr) return nullptr;
  auto search = [raw](std::span<const FunctionDef> defs) -> const FunctionDef* {
    for (const auto& def : defs) {
      if (def.raw == raw) return &def;
    }
    return nullptr;
  };
  if (dialect == Dialect::kVbox) {
    if (const FunctionDef* def = search(vbox_functions())) return def;
  }
  if (const FunctionDef* def = search(standard_functions())) return def;
  return search(extra_operators());
}

using Code = BlockProgram::Code;

Code binary_code(mu::ECmdCode cmd) {
  switch (cmd) {
    case mu::cmLE:
      return Code::kLe;
    case mu::cmGE:
      return Code::kGe;
    case mu::cmNEQ:
      return Code::kNeq;
    case mu::cmEQ:
      return Code::kEq;
    case mu::cmLT:
      return Code::kLt;
    case mu::cmGT:
      return Code::kGt;
    case mu::cmADD:
      return Code::kAdd;
    case mu::cmSUB:
      return Code::kSub;
    case mu::cmMUL:
      return Code::kMul;
    case mu::cmDIV:
      return Code::kDiv;
    case mu::cmPOW:
      return Code::kPow;
    case mu::cmLAND:
      return Code::kLand;
    default:
      return Code::kLor;
  }
}

}  // namespace

BlockProgram BlockProgram::translate(const mu::ParserByteCode& bytecode, const double* slots,
                                     std::size_t slot_count, Dialect dialect) {
  BlockProgram program;
  const mu::SToken* tok = bytecode.GetBase();
  auto var_index = [&](const double* ptr) -> std::optional<std::size_t> {
    if (ptr < slots || ptr >= slots + slot_count) return std::nullopt;
    return static_cast<std::size_t>(ptr - slots);
  };
  std::size_t depth = 0;
  auto unsupported = [&program](std::string what) {
    if (program.unsupported_.empty()) program.unsupported_ = std::move(what);
  };
  for (std::size_t k = 0; k < bytecode.GetSize() && tok[k].Cmd != mu::cmEND; ++k) {
    const mu::SToken& t = tok[k];
    Instr in;
    switch (t.Cmd) {
      case mu::cmVAR:
      case mu::cmVARMUL:
      case mu::cmVARPOW2:
      case mu::cmVARPOW3:
      case mu::cmVARPOW4: {
        const auto index = var_index(t.Val.ptr);
        if (!index) {
          unsupported("a variable bound outside the expression");
          break;
        }
        in.var = *index;
        in.a = t.Val.data;
        in.b = t.Val.data2;
        in.code = t.Cmd == mu::cmVAR       ? Code::kVar
                  : t.Cmd == mu::cmVARMUL  ? Code::kVarMul
                  : t.Cmd == mu::cmVARPOW2 ? Code::kVarPow2
                  : t.Cmd == mu::cmVARPOW3 ? Code::kVarPow3
                                           : Code::kVarPow4;
        ++depth;
        break;
      }
      case mu::cmVAL:
        in.code = Code::kVal;
        in.a = t.Val.data2;
        ++depth;
        break;
      case mu::cmLE:
      case mu::cmGE:
      case mu::cmNEQ:
      case mu::cmEQ:
      case mu::cmLT:
      case mu::cmGT:
      case mu::cmADD:
      case mu::cmSUB:
      case mu::cmMUL:
      case mu::cmDIV:
      case mu::cmPOW:
      case mu::cmLAND:
      case mu::cmLOR:
        in.code = binary_code(t.Cmd);
        --depth;
        break;
      case mu::cmFUNC: {
        in.code = Code::kFunc;
        in.fn = find_function(t.Fun.cb, dialect);
        in.argc = t.Fun.argc < 0 ? -t.Fun.argc : t.Fun.argc;
        if (in.fn == nullptr) unsupported("a function without a block kernel");
        if (in.argc == 0) {
          unsupported("a function without arguments");
          ++depth;
        } else {
          depth -= static_cast<std::size_t>(in.argc - 1);
        }
        if (in.argc > 64) unsupported("a function with more than 64 arguments");
        break;
      }
      case mu::cmIF:
      case mu::cmELSE:
      case mu::cmENDIF:
        unsupported("the ternary operator '?:' (if(c, a, b) runs block-wise)");
        break;
      default:
        unsupported(fmt::format("muparser token {}", static_cast<int>(t.Cmd)));
        break;
    }
    program.depth_ = std::max(program.depth_, depth);
    program.code_.push_back(in);
  }
  if (program.runnable() && depth != 1) unsupported("more than one result");
  return program;
}

void BlockProgram::run_together(const std::vector<Job>& jobs, std::size_t n) {
  static const auto run_block = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")
                                    ? &avx2::run_block
                                    : &baseline::run_block;
  for (const Job& job : jobs) {
    job.out->reserve(n);
    advise_huge_pages(*job.out);
  }
  std::vector<std::vector<const double*>> inputs;
  for (const Job& job : jobs) {
    auto& pointers = inputs.emplace_back();
    for (const Job::Input& input : job.inputs) {
      pointers.push_back(input.data != nullptr ? input.data : jobs.at(input.job).out->data());
    }
  }
  std::size_t slots = 0;
  for (const Job& job : jobs) slots += std::max<std::size_t>(job.program->depth_, 1);
  std::unique_ptr<double[]> storage(new double[slots * kBlock]);
  std::vector<std::vector<BlockSlot>> stacks;
  double* unused = storage.get();
  for (const Job& job : jobs) {
    auto& stack = stacks.emplace_back(std::max<std::size_t>(job.program->depth_, 1));
    for (BlockSlot& slot : stack) {
      slot.buf = unused;
      unused += kBlock;
    }
  }
  std::vector<const double*> streamed;  // the inputs read from memory
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    for (std::size_t k = 0; k < jobs[j].inputs.size(); ++k) {
      const double* input = inputs[j][k];
      if (jobs[j].inputs[k].data != nullptr &&
          std::find(streamed.begin(), streamed.end(), input) == streamed.end()) {
        streamed.push_back(input);
      }
    }
  }
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t len = std::min(kBlock, n - start);
    const std::size_t ahead = std::min(n, start + kPrefetchDistance);
    const std::size_t ahead_end = std::min(n, ahead + len);
    for (const double* input : streamed) {
      for (std::size_t i = ahead; i < ahead_end; i += kDoublesPerLine) {
        __builtin_prefetch(input + i);
      }
    }
    for (std::size_t j = 0; j < jobs.size(); ++j) {
      const Job& job = jobs[j];
      const std::vector<Instr>& code = job.program->code_;
      run_block(code.data(), code.size(), stacks[j].data(), inputs[j].data(), start, len);
      const BlockSlot& result = stacks[j][0];
      if (result.scalar) {
        job.out->insert(job.out->end(), len, result.value);
      } else {
        job.out->insert(job.out->end(), result.data, result.data + len);
      }
    }
  }
}

namespace {

// The largest exponent of a base unit the check follows (m^1000).
constexpr double kMaxUnitExponent = 1000.0;

// A dimension during the check: unknown (an input without a known unit), or known; numbers are
// "free" and take whatever dimension they meet.
struct DimEntry {
  std::optional<Dimension> dim;
  bool free = false;
  std::optional<double> value;
  std::string label;
};

bool same_ignoring_angle(const Dimension& a, const Dimension& b) {
  for (std::size_t i = 0; i < a.exponents.size(); ++i) {
    if (i != 3 && a.exponents[i] != b.exponents[i]) return false;
  }
  return true;
}

bool is_number(const Dimension& d) { return same_ignoring_angle(d, Dimension{}); }

Dimension combine(const Dimension& a, const Dimension& b, int sign) {
  Dimension out;
  for (std::size_t i = 0; i < out.exponents.size(); ++i) {
    out.exponents[i] = a.exponents[i] + sign * b.exponents[i];
  }
  return out;
}

Dimension angle() {
  Dimension d;
  d.exponents[3] = 1;
  return d;
}

}  // namespace

UnitCheck BlockProgram::check_units(const std::vector<std::string>& units,
                                    const std::vector<std::string>& labels) const {
  UnitCheck check;
  if (!runnable()) return check;
  std::vector<DimEntry> stack;
  auto push_var = [&](std::size_t var) {
    DimEntry e;
    e.label = labels[var];
    if (!units[var].empty()) {
      if (const auto unit = parse_unit(units[var])) e.dim = unit->dimension;
    }
    return e;
  };
  // The shared dimension of entries that must agree (+, -, comparisons, min, ...).
  auto agree = [&](const std::vector<DimEntry>& entries, std::string_view what) {
    DimEntry out;
    out.free = true;
    for (const auto& e : entries) {
      if (e.free) continue;
      if (!e.dim) return DimEntry{};
      if (out.free) {
        out = e;
        out.free = false;
        out.value.reset();
        continue;
      }
      if (!same_ignoring_angle(*out.dim, *e.dim)) {
        check.problems.push_back(fmt::format("{} '{}' ({}) and '{}' ({})", what, out.label,
                                             describe(*out.dim), e.label, describe(*e.dim)));
        return DimEntry{};
      }
    }
    out.value.reset();
    return out;
  };
  auto need_number = [&](const DimEntry& e, std::string_view fn) {
    if (e.dim && !e.free && !is_number(*e.dim)) {
      check.problems.push_back(fmt::format("'{}' of '{}' ({}) needs a pure number or an angle", fn,
                                           e.label, describe(*e.dim)));
    }
  };
  for (const Instr& in : code_) {
    switch (in.code) {
      case Code::kVar:
        stack.push_back(push_var(in.var));
        break;
      case Code::kVarMul: {
        DimEntry e = push_var(in.var);
        if (in.a != 1.0) {  // a product with a number, as in the multiplication rule below
          e.free = true;
          e.dim = Dimension{};
        }
        stack.push_back(e);
        break;
      }
      case Code::kVarPow2:
      case Code::kVarPow3:
      case Code::kVarPow4: {
        DimEntry e = push_var(in.var);
        const int k = in.code == Code::kVarPow2 ? 2 : (in.code == Code::kVarPow3 ? 3 : 4);
        if (e.dim) {
          for (int& x : e.dim->exponents) x *= k;
        }
        stack.push_back(e);
        break;
      }
      case Code::kVal: {
        DimEntry e;
        e.free = true;
        e.dim = Dimension{};
        e.value = in.a;
        e.label = fmt::format("{}", in.a);
        stack.push_back(e);
        break;
      }
      case Code::kFunc: {
        const std::size_t argc = static_cast<std::size_t>(in.argc);
        std::vector<DimEntry> args(stack.end() - static_cast<std::ptrdiff_t>(argc), stack.end());
        stack.resize(stack.size() - argc);
        DimEntry out;
        const std::string name(in.fn->name);
        switch (in.fn->rule) {
          case DimensionRule::kSame:
            out = args[0];
            break;
          case DimensionRule::kAllSame:
            out = agree(args, fmt::format("'{}' mixes", name));
            break;
          case DimensionRule::kDimensionless:
          case DimensionRule::kBitwise:
            out.free = true;
            out.dim = Dimension{};
            break;
          case DimensionRule::kAngleIn:
          case DimensionRule::kPureNumber:
            need_number(args[0], name);
            out.dim = Dimension{};
            break;
          case DimensionRule::kAngleOut:
            if (args.size() == 2) {
              (void)agree(args, fmt::format("'{}' mixes", name));
            } else if (name != "deg" && name != "rad") {
              need_number(args[0], name);
            }
            out.dim = angle();
            break;
          case DimensionRule::kSqrt:
            out = args[0];
            if (out.dim && !out.free) {
              for (int& x : out.dim->exponents) {
                if (x % 2 != 0) {
                  check.problems.push_back(fmt::format("'sqrt' of '{}' ({}) has no unit",
                                                       args[0].label, describe(*args[0].dim)));
                  out = DimEntry{};
                  break;
                }
                x /= 2;
              }
            }
            break;
          case DimensionRule::kIf:
            out = agree({args[1], args[2]}, "'if' chooses between");
            break;
        }
        std::string inner;
        for (const auto& a : args) inner += (inner.empty() ? "" : ", ") + a.label;
        out.label = fmt::format("{}({})", name, inner);
        out.value.reset();
        stack.push_back(out);
        break;
      }
      default: {
        DimEntry y = stack.back();
        stack.pop_back();
        DimEntry x = stack.back();
        stack.pop_back();
        DimEntry out;
        std::string op;
        switch (in.code) {
          case Code::kAdd:
            op = "+";
            out = agree({x, y}, "adding");
            break;
          case Code::kSub:
            op = "-";
            out = agree({x, y}, "subtracting");
            break;
          case Code::kLe:
          case Code::kGe:
          case Code::kNeq:
          case Code::kEq:
          case Code::kLt:
          case Code::kGt: {
            static constexpr const char* kOps[] = {"<=", ">=", "!=", "==", "<", ">"};
            op = kOps[static_cast<int>(in.code) - static_cast<int>(Code::kLe)];
            (void)agree({x, y}, "comparing");
            out.free = true;
            out.dim = Dimension{};
            break;
          }
          case Code::kMul:
          case Code::kDiv: {
            op = in.code == Code::kMul ? "*" : "/";
            const int sign = in.code == Code::kMul ? 1 : -1;
            // A number in a product may be a conversion factor (Speed*0.2777): the product
            // then adapts like a number.
            if (x.free || y.free) {
              out.free = true;
              out.dim = Dimension{};
            } else if (x.dim && y.dim) {
              out.dim = combine(*x.dim, *y.dim, sign);
            }
            break;
          }
          case Code::kPow:
            op = "^";
            if (x.free) {
              out.free = true;
              out.dim = Dimension{};
            } else if (x.dim && y.value && std::trunc(*y.value) == *y.value) {
              // A whole power multiplies the exponents; one beyond any unit (m^1e32) leaves
              // the dimension unknown rather than overflowing.
              Dimension powered = *x.dim;
              bool fits = true;
              for (int& e : powered.exponents) {
                const double exponent = e * *y.value;
                fits = fits && std::fabs(exponent) <= kMaxUnitExponent;
                if (fits) e = static_cast<int>(exponent);
              }
              if (fits) out.dim = powered;
            } else if (x.dim && !is_number(*x.dim)) {
              check.problems.push_back(fmt::format("'{}' ({}) is raised to a non-integer power",
                                                   x.label, describe(*x.dim)));
            } else if (x.dim) {
              out.dim = Dimension{};
            }
            break;
          default:
            op = in.code == Code::kLand ? "&&" : "||";
            out.free = true;
            out.dim = Dimension{};
            break;
        }
        out.label = fmt::format("{} {} {}", x.label, op, y.label);
        out.value.reset();
        stack.push_back(out);
        break;
      }
    }
  }
  // A result that adapts (a number, or a product with a number) has no fixed dimension.
  if (!stack.empty() && !stack.back().free) check.dimension = stack.back().dim;
  return check;
}

}  // namespace mathchan::detail
