#include "escape/core/model_registry.hpp"

#include <algorithm>
#include <cctype>
#include <mutex>
#include <stdexcept>
#include <string>

#include "escape/core/format.hpp"
#include "escape/core/model_system.hpp"

namespace escape {
namespace {

template <class Items, class Name>
std::string list_names(const Items& items, Name name_of) {
  std::string out;
  for (const auto& item : items) {
    out += (out.empty() ? "" : ", ") + name_of(item);
  }
  return out;
}

// Why `name` cannot name a coordinate, parameter or equilibrium: the command line reads them
// out of `--set NAME=VALUE`, `--section NAME=VALUE` and `--at A=1,B=2`. Empty when it can.
std::string name_problem(const std::string& name) {
  if (name.empty()) return "is empty";
  for (const char c : name) {
    if (c == '=' || c == ',' || std::isspace(static_cast<unsigned char>(c)) != 0) {
      return "contains '" + std::string(1, c) + "' (names are read out of NAME=VALUE lists)";
    }
  }
  return {};
}

void check_entry(const ModelEntry& entry) {
  if (entry.name.empty()) throw std::invalid_argument("a model needs a name");
  const std::size_t n = entry.coordinate_names.size();
  if (entry.degrees_of_freedom < 2 || n != 2 * static_cast<std::size_t>(entry.degrees_of_freedom)) {
    throw std::invalid_argument("model '" + entry.name + "' has " +
                                format_number(entry.degrees_of_freedom) +
                                " degrees of freedom but " + format_number(n) +
                                " coordinate names; expected q1..qN, p1..pN");
  }
  detail::check_names(entry.name, "coordinate", "coordinates", entry.coordinate_names);
  // A section is given as NAME=VALUE or dNAME=VALUE (relative to the equilibrium).
  for (const std::string& a : entry.coordinate_names) {
    for (const std::string& b : entry.coordinate_names) {
      if (a == "d" + b) {
        throw std::invalid_argument("model '" + entry.name + "': coordinate name '" + a +
                                    "' reads as the displacement of coordinate '" + b +
                                    "' (--section " + a + "=VALUE); rename one of them");
      }
    }
  }
  std::vector<std::string> parameter_names;
  for (const ParameterSpec& spec : entry.parameters) parameter_names.push_back(spec.name);
  detail::check_names(entry.name, "parameter", "parameters", parameter_names);
  if (!entry.equilibria || !entry.make_two_dof_system || !entry.make_system) {
    throw std::invalid_argument("model '" + entry.name + "' does not say how to build its system");
  }
}

struct Registry {
  std::mutex mutex;
  std::deque<ModelEntry> entries;

  Registry() {
    for (ModelEntry& entry : detail::builtin_model_entries()) add(std::move(entry));
  }

  void add(ModelEntry entry) {
    check_entry(entry);
    check_unique(entry, entries);
    entries.push_back(std::move(entry));
  }

  // All or none.
  void add(std::vector<ModelEntry> batch) {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      check_entry(batch[i]);
      check_unique(batch[i], entries);
      for (std::size_t j = 0; j < i; ++j) {
        if (batch[j].name == batch[i].name) {
          throw DuplicateModelError("model '" + batch[i].name + "' is defined twice (" +
                                    batch[i].origin() + ")");
        }
      }
    }
    for (ModelEntry& entry : batch) entries.push_back(std::move(entry));
  }

  static void check_unique(const ModelEntry& entry, const std::deque<ModelEntry>& existing) {
    const auto it = std::find_if(existing.begin(), existing.end(),
                                 [&](const ModelEntry& e) { return e.name == entry.name; });
    if (it != existing.end()) {
      throw DuplicateModelError("model '" + entry.name + "' (" + entry.origin() +
                                ") is already defined (" + it->origin() +
                                "); model names must be unique");
    }
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

void detail::check_names(const std::string& model, const std::string& kind,
                         const std::string& kinds, const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (const std::string problem = name_problem(names[i]); !problem.empty()) {
      throw std::invalid_argument("model '" + model + "': " + kind + " name '" + names[i] + "' " +
                                  problem);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (names[j] == names[i]) {
        throw std::invalid_argument("model '" + model + "' has two " + kinds + " named '" +
                                    names[i] + "' (" + kind + " names must be unique)");
      }
    }
  }
}

const std::deque<ModelEntry>& model_registry() {
  return registry().entries;
}

void register_model(ModelEntry entry) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.add(std::move(entry));
}

void register_models(std::vector<ModelEntry> entries) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.add(std::move(entries));
}

const ModelEntry& find_model(std::string_view name) {
  const auto& entries = model_registry();
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const ModelEntry& e) { return e.name == name; });
  if (it == entries.end()) {
    throw std::invalid_argument("unknown model '" + std::string(name) + "'; valid models: " +
                                list_names(entries, [](const ModelEntry& e) { return e.name; }));
  }
  return *it;
}

NamedEquilibrium find_equilibrium(const ModelEntry& model, const ParameterValues& values,
                                  std::string_view name) {
  const auto equilibria = model.equilibria(values);
  const auto named = [&](const NamedEquilibrium& e) { return e.name == name; };
  const auto it = std::find_if(equilibria.begin(), equilibria.end(), named);
  if (std::count_if(equilibria.begin(), equilibria.end(), named) > 1) {
    throw std::invalid_argument("model '" + model.name + "' has two equilibria named '" +
                                std::string(name) + "' (equilibrium names must be unique)");
  }
  if (it == equilibria.end()) {
    throw std::invalid_argument(
        "unknown equilibrium '" + std::string(name) + "' for model '" + model.name +
        "'; valid equilibria: " +
        list_names(equilibria, [](const NamedEquilibrium& e) { return e.name; }));
  }
  if (!it->exists) {
    throw std::invalid_argument("equilibrium '" + it->name + "' of model '" + model.name +
                                "' does not exist for these parameters: " + it->absent_reason);
  }
  return *it;
}

}  // namespace escape
