// Any model of the catalogue, of any number of degrees of freedom: find its saddle, linearize,
// normal form. `saddle_example` runs the ball on a rotating saddle surface, `saddle_example
// cr3bp L1` the spatial three-body problem.
#include <cstdlib>
#include <escape/core/model_registry.hpp>
#include <escape/core/saddle.hpp>
#include <iostream>
#include <map>
#include <string>

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "ball";
  const std::string equilibrium = argc > 2 ? argv[2] : "saddle";
  const escape::ModelEntry& model = escape::find_model(name);
  std::map<std::string, std::string> overrides;
  if (name == "ball") overrides = {{"omega", "1"}};
  const escape::ParameterValues values = model.resolve(overrides);
  const auto system = model.make_system(values);

  const auto guess = escape::find_equilibrium(model, values, equilibrium).guess;
  const escape::Saddle saddle = escape::analyze_saddle(*system, guess);
  const escape::SymplecticNormalForm& normal_form = saddle.normal_form;

  std::cout << name << ": " << saddle.degrees_of_freedom() << " degrees of freedom, saddle at "
            << saddle.state().transpose() << '\n'
            << "lambda = " << normal_form.lambda << ", omega_p = " << normal_form.omegas.front()
            << '\n'
            << "symplectic error = " << normal_form.symplectic_error << '\n';
  return normal_form.symplectic_error <= 1e-12 ? EXIT_SUCCESS : EXIT_FAILURE;
}
