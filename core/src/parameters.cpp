#include "escape/core/parameters.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"

namespace escape {
namespace {

template <class Items, class Name>
std::string join(const Items& items, Name name_of) {
  std::string out;
  for (const auto& item : items) {
    out += (out.empty() ? "" : ", ") + name_of(item);
  }
  return out;
}

std::string join(const std::vector<std::string>& items) {
  return join(items, [](const std::string& s) { return s; });
}

const ParameterSpec& find_spec(std::string_view model_name, const std::vector<ParameterSpec>& specs,
                               std::string_view name) {
  const auto it = std::find_if(specs.begin(), specs.end(),
                               [&](const ParameterSpec& s) { return s.name == name; });
  if (it == specs.end()) {
    throw std::invalid_argument(
        "unknown parameter '" + std::string(name) + "' for model '" + std::string(model_name) +
        "'; valid parameters: " + join(specs, [](const ParameterSpec& s) { return s.name; }));
  }
  return *it;
}

ParameterValue parsed(std::string_view model_name, const ParameterSpec& spec,
                      const std::string& text) {
  if (spec.is_choice()) {
    if (std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end()) {
      throw std::invalid_argument("parameter '" + spec.name + "' of model '" +
                                  std::string(model_name) + "' got '" + text +
                                  "'; expected one of: " + join(spec.choices));
    }
    return text;
  }
  double number = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(first, last, number);
  if (ec != std::errc() || ptr != last || !std::isfinite(number)) {
    throw std::invalid_argument("parameter '" + spec.name + "' of model '" +
                                std::string(model_name) + "' expects a finite number, got '" +
                                text + "'");
  }
  check_parameter(model_name, spec, number);
  return number;
}

using Entries = std::vector<std::pair<std::string, ParameterValue>>;

ParameterValue& entry(Entries& entries, std::string_view name) {
  return std::find_if(entries.begin(), entries.end(),
                      [&](const auto& e) { return e.first == name; })
      ->second;
}

// The values of the chosen presets, checked against the explicit overrides.
void apply_presets(std::string_view model_name, const std::vector<ParameterSpec>& specs,
                   const std::map<std::string, std::string>& overrides, Entries& entries) {
  for (const ParameterSpec& spec : specs) {
    if (!spec.is_preset()) continue;
    const std::string& chosen = std::get<std::string>(entry(entries, spec.name));
    const auto preset = std::find_if(spec.presets.begin(), spec.presets.end(),
                                     [&](const ParameterPreset& p) { return p.choice == chosen; });
    for (const auto& [name, value] : preset->values) {
      ParameterValue& current = entry(entries, name);
      if (overrides.count(name) != 0 && std::get<double>(current) != value) {
        std::string free_choices;
        for (const ParameterPreset& p : spec.presets) {
          if (p.values.empty()) free_choices += (free_choices.empty() ? "" : " or ") + p.choice;
        }
        throw std::invalid_argument(
            std::string(model_name) + ": " + spec.name + " = " + chosen + " sets " + name + " = " +
            format_number(value) + ", but " + name + " = " +
            format_number(std::get<double>(current)) + " was also given" +
            (free_choices.empty()
                 ? std::string()
                 : "; use " + spec.name + " = " + free_choices + " for another " + name));
      }
      current = value;
    }
  }
}

}  // namespace

bool ParameterRange::contains(double value) const {
  if (lower && !(lower_inclusive ? value >= *lower : value > *lower)) return false;
  if (upper && !(upper_inclusive ? value <= *upper : value < *upper)) return false;
  return true;
}

std::string ParameterRange::text() const {
  if (lower && upper) {
    return "in " + std::string(lower_inclusive ? "[" : "(") + format_number(*lower) + ", " +
           format_number(*upper) + (upper_inclusive ? "]" : ")");
  }
  if (lower) return (lower_inclusive ? ">= " : "> ") + format_number(*lower);
  if (upper) return (upper_inclusive ? "<= " : "< ") + format_number(*upper);
  return "";
}

void check_parameter(std::string_view model_name, const ParameterSpec& spec, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(model_name) + ": parameter " + spec.name +
                                " must be a finite number, got " + format_number(value));
  }
  if (!spec.range.contains(value)) {
    throw std::invalid_argument(std::string(model_name) + ": parameter " + spec.name + " must be " +
                                spec.range.text() + ", got " + format_number(value) +
                                (spec.range.reason.empty() ? "" : " (" + spec.range.reason + ")"));
  }
}

const ParameterValue& ParameterValues::find(std::string_view name) const {
  const auto it = std::find_if(entries_.begin(), entries_.end(),
                               [&](const auto& e) { return e.first == name; });
  if (it == entries_.end()) {
    throw std::invalid_argument("no parameter named '" + std::string(name) + "'");
  }
  return it->second;
}

double ParameterValues::real(std::string_view name) const {
  const auto* number = std::get_if<double>(&find(name));
  if (number == nullptr) {
    throw std::invalid_argument("parameter '" + std::string(name) + "' is not a number");
  }
  return *number;
}

const std::string& ParameterValues::choice(std::string_view name) const {
  const auto* text = std::get_if<std::string>(&find(name));
  if (text == nullptr) {
    throw std::invalid_argument("parameter '" + std::string(name) + "' is not a choice");
  }
  return *text;
}

bool ParameterValues::contains(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const auto& e) { return e.first == name; });
}

ParameterValues resolve_parameters(std::string_view model_name,
                                   const std::vector<ParameterSpec>& specs,
                                   const std::map<std::string, std::string>& overrides) {
  Entries entries;
  entries.reserve(specs.size());
  for (const auto& spec : specs) {
    entries.emplace_back(spec.name, spec.default_value);
  }
  for (const auto& [name, text] : overrides) {
    entry(entries, name) = parsed(model_name, find_spec(model_name, specs, name), text);
  }
  apply_presets(model_name, specs, overrides, entries);
  return ParameterValues(std::move(entries));
}

std::optional<std::string> preset_setting(const std::vector<ParameterSpec>& specs,
                                          const ParameterValues& values, std::string_view name) {
  for (const ParameterSpec& spec : specs) {
    if (!spec.is_preset() || !values.contains(spec.name)) continue;
    const std::string& chosen = values.choice(spec.name);
    for (const ParameterPreset& preset : spec.presets) {
      if (preset.choice != chosen) continue;
      for (const auto& value : preset.values) {
        if (value.first == name) return spec.name + " = " + chosen;
      }
    }
  }
  return std::nullopt;
}

std::string to_string(const ParameterValue& value) {
  if (const auto* number = std::get_if<double>(&value)) {
    return format_number(*number);
  }
  return std::get<std::string>(value);
}

}  // namespace escape
