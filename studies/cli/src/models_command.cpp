// escape models: the model catalogue, as text or JSON.

#include <algorithm>
#include <array>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"

namespace escape::cli {
namespace {

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (const auto& item : items) {
    out += (out.empty() ? "" : separator) + item;
  }
  return out;
}

std::string value_text(const ParameterValue& value) {
  if (const auto* number = std::get_if<double>(&value)) {
    return format_number(*number);
  }
  return std::get<std::string>(value);
}

ParameterValues default_values(const ModelEntry& entry) {
  return entry.resolve();
}

// The values a preset choice sets, e.g. "mu = 0.01215"; "" for none.
std::string preset_text(const ParameterPreset& preset) {
  std::string out;
  for (const auto& [name, value] : preset.values) {
    out += (out.empty() ? "" : ", ") + name + " = " + format_number(value);
  }
  return out;
}

Json model_json(const ModelEntry& entry) {
  Json parameters = Json::array();
  for (const ParameterSpec& spec : entry.parameters) {
    Json item = {
        {"name", spec.name},
        {"default", json_parameter_value(spec.default_value)},
        {"unit", spec.unit},
        {"description", spec.description},
    };
    if (spec.is_choice()) {
      item["choices"] = spec.choices;
    }
    if (spec.range.bounded()) {
      item["range"] = spec.range.text();
    }
    if (spec.is_preset()) {
      Json presets = Json::object();
      for (const ParameterPreset& preset : spec.presets) {
        Json values = Json::object();
        for (const auto& [name, value] : preset.values) values[name] = value;
        presets[preset.choice] = std::move(values);
      }
      item["presets"] = std::move(presets);
    }
    parameters.push_back(std::move(item));
  }
  Json equilibria = Json::array();
  for (const NamedEquilibrium& equilibrium : entry.equilibria(default_values(entry))) {
    Json item{{"name", equilibrium.name}, {"description", equilibrium.description}};
    if (equilibrium.exists) {
      item["guess"] = json_matrix(equilibrium.guess);
    } else {
      item["guess"] = nullptr;
      item["absent"] = equilibrium.absent_reason;
    }
    equilibria.push_back(std::move(item));
  }
  return Json{
      {"name", entry.name},
      {"summary", entry.summary},
      {"origin", entry.origin},
      {"degrees_of_freedom", entry.degrees_of_freedom},
      {"coordinates", entry.coordinate_names},
      {"parameters", std::move(parameters)},
      {"equilibria", std::move(equilibria)},
  };
}

void write_model_text(std::ostream& out, const ModelEntry& entry) {
  out << entry.name << ": " << entry.summary << "\n";
  if (entry.origin != "built-in") out << "  from: " << entry.origin << "\n";
  out << "  coordinates: " << join(entry.coordinate_names, ", ") << "\n";
  out << "  parameters (name = default [unit] or {choices}, allowed range):\n";
  std::vector<std::array<std::string, 4>> rows;  // name, default, unit, description
  for (const ParameterSpec& spec : entry.parameters) {
    // (Appending, not "{" + text + "}": GCC 12 warns falsely about the latter, -Wrestrict.)
    std::string kind(spec.is_choice() ? "{" : "[");
    kind += spec.is_choice() ? join(spec.choices, ", ") : spec.unit;
    kind += spec.is_choice() ? "}" : "]";
    std::string description = spec.description;
    if (spec.range.bounded()) description = spec.range.text() + "; " + description;
    for (const ParameterPreset& preset : spec.presets) {
      if (!preset.values.empty()) description += "; " + preset.choice + ": " + preset_text(preset);
    }
    rows.push_back({spec.name, value_text(spec.default_value), kind, description});
  }
  std::array<std::size_t, 3> width{};
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < width.size(); ++i) {
      width[i] = std::max(width[i], row[i].size());
    }
  }
  const auto pad = [](const std::string& text, std::size_t w) {
    return text + std::string(w - text.size(), ' ');
  };
  for (const auto& row : rows) {
    out << "    " << pad(row[0], width[0]) << " = " << pad(row[1], width[1]) << "  "
        << pad(row[2], width[2]) << "  " << row[3] << "\n";
  }
  out << "  equilibria:\n";
  for (const NamedEquilibrium& equilibrium : entry.equilibria(default_values(entry))) {
    out << "    " << equilibrium.name << ": " << equilibrium.description
        << (equilibrium.exists ? ""
                               : " (absent at the defaults: " + equilibrium.absent_reason + ")")
        << "\n";
  }
}

}  // namespace

int run_models(const CommandContext& context) {
  bool as_json = false;
  std::string only;
  OutputArguments output;
  po::options_description options("Options");
  auto add = options.add_options();
  add("json", po::bool_switch(&as_json), "print JSON instead of text");
  add("model", po::value(&only)->value_name("M"), "show only this model");
  if (!parse_command_line(context, {options, output_options(output)})) {
    return kExitSuccess;  // --help printed
  }

  std::vector<const ModelEntry*> entries;
  if (!only.empty()) {
    entries.push_back(&find_model(only));
  } else {
    for (const ModelEntry& entry : model_registry()) {
      entries.push_back(&entry);
    }
  }

  if (as_json) {
    Json models = Json::array();
    for (const ModelEntry* entry : entries) {
      models.push_back(model_json(*entry));
    }
    write_json(context.out, Json{{"models", std::move(models)}}, output.style());
    return kExitSuccess;
  }
  bool first = true;
  for (const ModelEntry* entry : entries) {
    if (!first) context.out << "\n";
    first = false;
    write_model_text(context.out, *entry);
  }
  return kExitSuccess;
}

}  // namespace escape::cli
