#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <muParserBytecode.h>

#include "expression_functions.hpp"
#include "mathchan/expression.hpp"

namespace mathchan::detail {

// muparser's optimised bytecode (constant-folded RPN with fused VARMUL/VARPOW tokens) translated
// into instructions that run block-wise over arrays: each instruction works on a block of
// samples at once, so arithmetic vectorises and functions run their vector kernels.
class BlockProgram {
 public:
  enum class Code {
    kVar,
    kVal,
    kVarMul,
    kVarPow2,
    kVarPow3,
    kVarPow4,
    kLe,
    kGe,
    kNeq,
    kEq,
    kLt,
    kGt,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kPow,
    kLand,
    kLor,
    kFunc,
  };
  struct Instr {
    Code code = Code::kVal;
    std::size_t var = 0;
    double a = 0.0;
    double b = 0.0;
    const FunctionDef* fn = nullptr;
    int argc = 0;
  };

  // `slots[0..slot_count)` are the addresses the variables were bound to when muparser compiled.
  static BlockProgram translate(const mu::ParserByteCode& bytecode, const double* slots,
                                std::size_t slot_count, Dialect dialect);

  // False when a token is not understood (if-then-else, an unknown function, ...).
  [[nodiscard]] bool runnable() const noexcept { return unsupported_.empty(); }
  [[nodiscard]] const std::string& unsupported() const noexcept { return unsupported_; }

  // One program of run_together(): its inputs (one per variable) and the array it fills.
  struct Job {
    // The samples of an input, or (data null) the result of the earlier job jobs[job].
    struct Input {
      const double* data = nullptr;
      std::size_t job = 0;
    };
    const BlockProgram* program = nullptr;
    std::vector<Input> inputs;
    std::vector<double>* out = nullptr;
  };

  // Appends f(inputs[0][i], inputs[1][i], ...), i < n, to each job's empty `out` (no
  // zero-filled buffer first), block by block and job by job within a block: a job reading an
  // earlier job's result reads the block just computed, from cache instead of memory.
  static void run_together(const std::vector<Job>& jobs, std::size_t n);

  // Dimension propagation (see Expression::check_units); `labels` name the variables.
  [[nodiscard]] UnitCheck check_units(const std::vector<std::string>& units,
                                      const std::vector<std::string>& labels) const;

 private:
  std::vector<Instr> code_;
  std::size_t depth_ = 0;
  std::string unsupported_;
};

// One stack entry of a block: a scalar, a view of an input, or a block in its own buffer.
struct BlockSlot {
  double* buf = nullptr;
  const double* data = nullptr;
  bool scalar = false;
  double value = 0.0;
};

// Runs `code` over samples [start, start + len) (len <= the block size); the result is in
// stack[0]. One implementation per instruction set (block_runner.inc).
namespace baseline {
void run_block(const BlockProgram::Instr* code, std::size_t count, BlockSlot* stack,
               const double* const* inputs, std::size_t start, std::size_t len);
}
namespace avx2 {
void run_block(const BlockProgram::Instr* code, std::size_t count, BlockSlot* stack,
               const double* const* inputs, std::size_t start, std::size_t len);
}

}  // namespace mathchan::detail
