#pragma once
// Model parameters as named values. A model declares each parameter once, in its parameter
// table (parameter_table.hpp), which produces one ParameterSpec per parameter: name,
// default, unit, meaning, allowed range or choices, and for a preset the values it sets.
// Users override parameters by name (text as typed, e.g. `--set omega=1.5`), and the
// resolved ParameterValues are what the catalogue, the command-line tool and the studies'
// meta.json see.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace escape {

// A real number or, for enumerated parameters such as the damping kind, a choice name.
using ParameterValue = std::variant<double, std::string>;

// The allowed values of a real parameter: an interval, open or closed at either end (no
// bound: unbounded on that side). Values must always be finite.
struct ParameterRange {
  std::optional<double> lower;
  bool lower_inclusive = true;
  std::optional<double> upper;
  bool upper_inclusive = true;
  std::string reason;  // why, quoted in the error (e.g. "the surface has no saddle otherwise")

  bool bounded() const { return lower.has_value() || upper.has_value(); }
  bool contains(double value) const;
  // "> 0", ">= 0", "< 0", "in (0, 0.5]"; empty when unbounded.
  std::string text() const;
};

// One choice of a preset parameter and the real parameters it sets (none: "custom").
struct ParameterPreset {
  std::string choice;
  std::vector<std::pair<std::string, double>> values;
};

struct ParameterSpec {
  std::string name;
  ParameterValue default_value;
  std::string unit;  // "1" for dimensionless, "" for choices
  std::string description;
  std::vector<std::string> choices;      // non-empty for enumerated parameters
  ParameterRange range;                  // real parameters
  std::vector<ParameterPreset> presets;  // non-empty for a preset (one per choice)

  bool is_choice() const { return !choices.empty(); }
  bool is_preset() const { return !presets.empty(); }
};

// The full, ordered set of values of a model's parameters (defaults included).
class ParameterValues {
 public:
  ParameterValues() = default;
  explicit ParameterValues(std::vector<std::pair<std::string, ParameterValue>> entries)
      : entries_(std::move(entries)) {}

  // Throws std::invalid_argument naming the parameter if it is missing or not of the
  // requested kind.
  double real(std::string_view name) const;
  const std::string& choice(std::string_view name) const;
  bool contains(std::string_view name) const;

  const std::vector<std::pair<std::string, ParameterValue>>& entries() const { return entries_; }

 private:
  const ParameterValue& find(std::string_view name) const;
  std::vector<std::pair<std::string, ParameterValue>> entries_;
};

// Start from the specs' defaults, apply the overrides (name -> text as typed by a user,
// e.g. {"omega", "1.5"}), then the values of the chosen presets. Unknown names,
// unparsable or non-finite numbers, values out of range, invalid choices and an explicit
// value that contradicts the chosen preset raise std::invalid_argument naming the model,
// the parameter, the value and what is valid.
ParameterValues resolve_parameters(std::string_view model_name,
                                   const std::vector<ParameterSpec>& specs,
                                   const std::map<std::string, std::string>& overrides);

// The preset choice that sets `name` in `values` (e.g. "preset = sun-jupiter" for mu), or
// nothing when no chosen preset sets it: such a parameter cannot be varied on its own.
std::optional<std::string> preset_setting(const std::vector<ParameterSpec>& specs,
                                          const ParameterValues& values, std::string_view name);

// Throws std::invalid_argument "<model>: parameter <name> must be <range>, got <value>"
// (with the range's reason) unless value is finite and in the spec's range.
void check_parameter(std::string_view model_name, const ParameterSpec& spec, double value);

std::string to_string(const ParameterValue& value);

}  // namespace escape
