#pragma once
// The catalogue of models, as the command-line tool and the studies see them: each entry
// names a model, documents its parameters and canonical coordinates, lists its named
// equilibria (with a starting guess for the solver) and builds its system. It holds the
// built-in models (core/include/escape/core/models/) and every model registered since:
//
//   escape::register_model<QuarticSaddle>();            // a model compiled into the program
//   escape::load_model_plugin("libquartic_saddle.so");  // model_plugin.hpp
//
// Register models before starting threads that read the catalogue; entries are never
// removed, and references to them stay valid.

#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/format.hpp"
#include "escape/core/model_description.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/parameters.hpp"
#include "escape/core/types.hpp"

namespace escape {

struct NamedEquilibrium {
  std::string name;
  std::string description;
  Eigen::VectorXd guess;      // starting point for the equilibrium solver, of size 2N
  bool exists = true;         // false: not for these parameters
  std::string absent_reason;  // why it does not exist
};

// A named point of position space (N coordinates), e.g. where H is singular.
struct NamedPosition {
  std::string name;
  Eigen::VectorXd position;
};

struct ModelEntry {
  std::string name;
  std::string summary;
  int degrees_of_freedom = kDegreesOfFreedom;
  std::vector<std::string> coordinate_names;  // canonical (q1, .., qN, p1, .., pN)
  std::vector<ParameterSpec> parameters;
  std::function<std::vector<NamedEquilibrium>(const ParameterValues&)> equilibria;
  // Validates the parameters (std::invalid_argument) and builds the 2-DOF system of the
  // fixed-size kernels; for a model of another N it throws std::invalid_argument saying so.
  std::function<std::unique_ptr<TwoDofSystem>(const ParameterValues&)> make_two_dof_system;
  // The same for the N-DOF layer, for every model (2-DOF ones included).
  std::function<std::unique_ptr<DynamicalSystem>(const ParameterValues&)> make_system;
  // Named quantities of an equilibrium state (none for most models).
  std::vector<std::string> quantity_names;
  std::function<std::vector<double>(const ParameterValues&, const Eigen::VectorXd&)> quantities;
  // Where H is singular in position space, by name (empty for most models).
  std::function<std::vector<NamedPosition>(const ParameterValues&)> singularities;
  std::string plugin;  // the file of the plugin that defined it; empty: compiled in

  // "built-in" or "plugin <file>", for messages and listings.
  std::string origin() const { return plugin.empty() ? "built-in" : "plugin " + plugin; }

  // The defaults with the overrides applied (resolve_parameters with this model's specs).
  ParameterValues resolve(const std::map<std::string, std::string>& overrides = {}) const {
    return resolve_parameters(name, parameters, overrides);
  }
};

const std::deque<ModelEntry>& model_registry();

// A model name that is already in the catalogue.
class DuplicateModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Adds an entry; throws DuplicateModelError if its name is taken (naming who has it) and
// std::invalid_argument if the entry is malformed: no name, coordinates that are not 2N
// names, a coordinate or parameter name that is empty, given twice or holds '=', ',' or
// white space, or a coordinate named like the displacement ("dx") of another ("x").
void register_model(ModelEntry entry);
// The same for several entries, all or none.
void register_models(std::vector<ModelEntry> entries);

// Throws std::invalid_argument listing the valid model names.
const ModelEntry& find_model(std::string_view name);

// Throws std::invalid_argument listing the model's equilibrium names when `name` is not
// one of them, saying why when it is one that does not exist for these values, and saying
// so when two equilibria have that name.
NamedEquilibrium find_equilibrium(const ModelEntry& model, const ParameterValues& values,
                                  std::string_view name);

namespace detail {
// Throws std::invalid_argument naming the model and the name if one of `names` (of a `kind`,
// plural `kinds`) is empty, holds '=', ',' or white space, or is given twice.
void check_names(const std::string& model, const std::string& kind, const std::string& kinds,
                 const std::vector<std::string>& names);
}  // namespace detail

// The catalogue entry of a DescribedModel (model_description.hpp); throws
// std::invalid_argument if two of its equilibria have one name.
template <DescribedModel M>
ModelEntry make_model_entry() {
  const ModelDescription<M>& d = description_of<M>();
  std::vector<std::string> equilibrium_names;
  for (const auto& e : d.equilibria) equilibrium_names.push_back(e.name);
  detail::check_names(d.name, "equilibrium", "equilibria", equilibrium_names);
  ModelEntry entry;
  entry.name = d.name;
  entry.summary = d.summary;
  entry.degrees_of_freedom = M::degrees_of_freedom;
  entry.coordinate_names = d.coordinates;
  entry.parameters = d.parameters.specs();
  const auto model_at = [&d](const ParameterValues& values) {
    return M{d.parameters.from(d.name, values)};
  };
  entry.equilibria = [&d, model_at](const ParameterValues& values) {
    const M model = model_at(values);
    std::vector<NamedEquilibrium> out;
    for (const auto& e : d.equilibria) {
      const EquilibriumGuess guess = e.guess(model);
      if (!guess.state) {
        out.push_back({e.name, e.description, Eigen::VectorXd::Zero(2 * M::degrees_of_freedom),
                       false, guess.note});
        continue;
      }
      out.push_back({e.name,
                     guess.note.empty() ? e.description : e.description + "; " + guess.note,
                     *guess.state,
                     true,
                     {}});
    }
    return out;
  };
  if constexpr (TwoDofHamiltonianModel<M>) {
    entry.make_two_dof_system = [model_at](const ParameterValues& values) {
      return std::unique_ptr<TwoDofSystem>(
          std::make_unique<TwoDofModelSystem<M>>(model_at(values)));
    };
  } else {
    entry.make_two_dof_system =
        [name = d.name](const ParameterValues&) -> std::unique_ptr<TwoDofSystem> {
      throw std::invalid_argument(
          name + " has " + format_number(M::degrees_of_freedom) +
          " degrees of freedom; this computation is implemented for 2 so far (the linear "
          "theory, escape linearize and escape transition take any N)");
    };
  }
  entry.make_system = [model_at](const ParameterValues& values) {
    return make_system(model_at(values));
  };
  if (!d.singularities.empty()) {
    entry.singularities = [&d, model_at](const ParameterValues& values) {
      const M model = model_at(values);
      std::vector<NamedPosition> out;
      for (const auto& singular : d.singularities) {
        out.push_back({singular.name, singular.position(model)});
      }
      return out;
    };
  }
  entry.quantity_names = d.quantity_names;
  if (d.quantities) {
    entry.quantities = [&d, model_at](const ParameterValues& values, const Eigen::VectorXd& z) {
      return d.quantities(model_at(values), typename ModelDescription<M>::ModelState(z));
    };
  }
  return entry;
}

template <DescribedModel M>
void register_model() {
  register_model(make_model_entry<M>());
}

namespace detail {
// The built-in models in catalogue order (generated from core/CMakeLists.txt's model list).
std::vector<ModelEntry> builtin_model_entries();
}  // namespace detail

}  // namespace escape
