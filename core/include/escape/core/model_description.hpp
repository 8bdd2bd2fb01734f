#pragma once
// ModelDescription<M>: everything about a model that is not its equations, declared once in
// the model's own file by `static ModelDescription<M> describe()`: the name and a summary,
// the canonical coordinates (q1..qN, p1..pN), the parameter table, the named equilibria with
// their starting guesses, optionally named quantities of an equilibrium (the PCR3BP's
// b1, b2, b3) that `escape continue` prints along a branch, and the named singular points of H
// in position space (the three-body problems' primaries), so that a section through one is
// reported by name.
//
//   static escape::ModelDescription<QuarticSaddle> describe() {
//     escape::ModelDescription<QuarticSaddle> d("quartic_saddle", "coupled quartic saddle");
//     d.coordinates = {"x", "y", "px", "py"};
//     d.parameters.real("c", &Parameters::c, "1", "linear damping").at_least(0);
//     d.equilibrium("saddle", "the saddle at the origin", escape::State::Zero());
//     return d;
//   }

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "escape/core/model.hpp"
#include "escape/core/parameter_table.hpp"
#include "escape/core/types.hpp"

namespace escape {

// Where the equilibrium solver starts, or why the equilibrium does not exist for the given
// parameters (it is known, but absent: "S1 needs N_T > P_2 = 149.6 N").
struct EquilibriumGuess {
  std::optional<Eigen::VectorXd> state;  // of the model's size 2N
  std::string note;  // appended to the equilibrium's description, or why it is absent

  static EquilibriumGuess at(const Eigen::VectorXd& state, std::string note = {}) {
    return {state, std::move(note)};
  }
  static EquilibriumGuess absent(std::string reason) { return {std::nullopt, std::move(reason)}; }
};

template <class M>
struct ModelDescription {
  using Parameters = typename M::Parameters;
  using ModelState = StateOf<kModelDof<M>>;
  using Guess = std::function<EquilibriumGuess(const M& model)>;
  using Quantities = std::function<std::vector<double>(const M& model, const ModelState& z)>;

  struct TwoDofEquilibrium {
    std::string name;
    std::string description;
    Guess guess;
  };
  using Position = std::function<Eigen::VectorXd(const M& model)>;  // N positions
  struct Singularity {
    std::string name;
    Position position;
  };

  ModelDescription(std::string model_name, std::string model_summary)
      : name(std::move(model_name)), summary(std::move(model_summary)) {}

  void equilibrium(std::string equilibrium_name, std::string description, const ModelState& guess) {
    equilibria.push_back({std::move(equilibrium_name), std::move(description),
                          [guess](const M&) { return EquilibriumGuess::at(guess); }});
  }
  void equilibrium(std::string equilibrium_name, std::string description, Guess guess) {
    equilibria.push_back({std::move(equilibrium_name), std::move(description), std::move(guess)});
  }
  // A point of position space where H is singular (a primary of a three-body problem).
  void singularity(std::string singularity_name, Position position) {
    singularities.push_back({std::move(singularity_name), std::move(position)});
  }
  void equilibrium_quantities(std::vector<std::string> names, Quantities function) {
    quantity_names = std::move(names);
    quantities = std::move(function);
  }

  std::string name;
  std::string summary;
  std::vector<std::string> coordinates;  // q1..qN, p1..pN
  ParameterTable<Parameters> parameters;
  std::vector<TwoDofEquilibrium> equilibria;
  std::vector<std::string> quantity_names;
  Quantities quantities;
  std::vector<Singularity> singularities;
};

template <class M>
concept DescribedModel = HamiltonianModel<M> && requires {
  typename M::Parameters;
  { M::degrees_of_freedom } -> std::convertible_to<int>;
  { M::describe() } -> std::convertible_to<ModelDescription<M>>;
};

// The model's description, built once.
template <DescribedModel M>
const ModelDescription<M>& description_of() {
  static const ModelDescription<M> description = M::describe();
  return description;
}

// Throws std::invalid_argument naming the first parameter of p out of its range.
template <DescribedModel M>
void validate_parameters(const typename M::Parameters& p) {
  const ModelDescription<M>& d = description_of<M>();
  d.parameters.validate(d.name, p);
}

template <DescribedModel M>
const std::vector<ParameterSpec>& parameter_specs() {
  return description_of<M>().parameters.specs();
}

// The typed parameters from resolved values (see resolve_parameters), range-checked.
template <DescribedModel M>
typename M::Parameters parameters_from(const ParameterValues& values) {
  const ModelDescription<M>& d = description_of<M>();
  return d.parameters.from(d.name, values);
}

// The values of p by name, in table order: what a study writes to its meta.json.
template <DescribedModel M>
ParameterValues parameter_values(const typename M::Parameters& p) {
  return description_of<M>().parameters.values(p);
}

}  // namespace escape
