#include "escape/cli/json.hpp"

#include <charconv>
#include <system_error>
#include <variant>

namespace escape::cli {
namespace {

constexpr auto kErrorHandler = Json::error_handler_t::replace;  // invalid UTF-8 -> U+FFFD

std::string dump_scalar(const Json& value) {
  return value.dump(-1, ' ', false, kErrorHandler);
}

bool is_scalar_array(const Json& value) {
  for (const Json& element : value) {
    if (element.is_structured()) return false;
  }
  return true;
}

void write_pretty(std::string& out, const Json& value, int indent) {
  constexpr int kStep = 2;
  if (!value.is_structured()) {
    out += dump_scalar(value);
    return;
  }
  const bool object = value.is_object();
  if (value.empty()) {
    out += object ? "{}" : "[]";
    return;
  }
  if (!object && is_scalar_array(value)) {
    out += '[';
    bool first = true;
    for (const Json& element : value) {
      out += first ? "" : ", ";
      out += dump_scalar(element);
      first = false;
    }
    out += ']';
    return;
  }
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = value.begin(); it != value.end(); ++it) {
    out += first ? "" : ",\n";
    first = false;
    out.append(static_cast<std::size_t>(indent + kStep), ' ');
    if (object) {
      out += dump_scalar(Json(it.key()));
      out += ": ";
    }
    write_pretty(out, it.value(), indent + kStep);
  }
  out += '\n';
  out.append(static_cast<std::size_t>(indent), ' ');
  out += object ? '}' : ']';
}

}  // namespace

Json json_complex(std::complex<double> z) {
  return Json::array({z.real(), z.imag()});
}

Json json_parameter_value(const ParameterValue& value) {
  return std::visit([](const auto& v) { return Json(v); }, value);
}

Json json_parameters(const ParameterValues& values) {
  Json out = Json::object();
  for (const auto& [name, value] : values.entries()) {
    out[name] = json_parameter_value(value);
  }
  return out;
}

Json json_equilibrium_summary(const EquilibriumSummary& summary) {
  return Json{
      {"converged", summary.converged},
      {"iterations", summary.iterations},
      {"initial_residual", summary.initial_residual},
      {"final_residual", summary.final_residual},
      {"residual_tolerance", summary.residual_tolerance},
      {"termination", summary.termination},
      {"message", summary.message},
  };
}

std::string format_json(const Json& value, JsonStyle style) {
  if (style == JsonStyle::kCompact) {
    return value.dump(-1, ' ', false, kErrorHandler);
  }
  std::string out;
  write_pretty(out, value, 0);
  return out;
}

void write_json(std::ostream& out, const Json& value, JsonStyle style) {
  out << format_json(value, style) << '\n';
}

}  // namespace escape::cli
