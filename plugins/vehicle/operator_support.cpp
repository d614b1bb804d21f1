#include "vehicle/operator_support.hpp"

#include <cmath>

#include <fmt/format.h>

#include "mathchan/error.hpp"

namespace mathchan::vehicle {

const TimeBasePtr& common_time_base(std::string_view op, const OperatorArgs& args) {
  const ChannelPtr* first = nullptr;
  for (const ChannelPtr& input : args.inputs) {
    if (!input) continue;
    if (first == nullptr) {
      first = &input;
    } else if (!input->aligned_with(**first)) {
      throw OperatorError(fmt::format(
          "operator '{}': channels '{}' and '{}' are on different time bases; resample one onto "
          "the other first",
          op, (*first)->name(), input->name()));
    }
  }
  if (first == nullptr) throw OperatorError(fmt::format("operator '{}' got no input", op));
  return (*first)->time_base();
}

std::string output_name(std::string_view op, const OperatorArgs& args) {
  std::string out(op);
  out += '(';
  bool first = true;
  for (const ChannelPtr& input : args.inputs) {
    if (!input) continue;
    if (!first) out += ',';
    out += input->name();
    first = false;
  }
  out += ')';
  return out;
}

OperatorInfo vehicle_info(std::string name, std::string summary, std::string output_unit) {
  OperatorInfo info;
  info.name = std::move(name);
  info.group = "vehicle";
  info.summary = std::move(summary);
  info.output_unit = std::move(output_unit);
  return info;
}

std::string cat(std::initializer_list<std::string_view> pieces) {
  std::size_t size = 0;
  for (std::string_view piece : pieces) size += piece.size();
  std::string out;
  out.reserve(size);
  for (std::string_view piece : pieces) out.append(piece);
  return out;
}

ChannelPtr make_channel(std::string name, std::string unit, SignConvention convention,
                        const TimeBasePtr& time, std::vector<double> values,
                        std::string description) {
  ChannelInfo info;
  info.name = std::move(name);
  info.unit = std::move(unit);
  info.convention = convention;
  info.description = std::move(description);
  return Channel::create(std::move(info), time, std::move(values));
}

bool flag(std::string_view op, const Parameters& params, std::string_view name) {
  const double value = params.number(name);
  if (value != 0.0 && value != 1.0) {
    throw OperatorError(
        fmt::format("operator '{}': parameter '{}' must be 0 or 1, got {}", op, name, value));
  }
  return value == 1.0;
}

double positive(std::string_view op, const Parameters& params, std::string_view name,
                bool allow_zero) {
  const double value = params.number(name);
  if (!std::isfinite(value) || value < 0.0 || (!allow_zero && value == 0.0)) {
    throw OperatorError(fmt::format("operator '{}': parameter '{}' must be {} 0, got {}", op, name,
                                    allow_zero ? ">=" : ">", value));
  }
  return value;
}

double finite(std::string_view op, const Parameters& params, std::string_view name) {
  const double value = params.number(name);
  if (!std::isfinite(value)) {
    throw OperatorError(fmt::format("operator '{}': parameter '{}' must be a finite number, got {}",
                                    op, name, value));
  }
  return value;
}

}  // namespace mathchan::vehicle
