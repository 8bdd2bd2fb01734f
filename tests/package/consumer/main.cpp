// The ball on a rotating saddle surface: find the saddle, linearize, normal form.
#include <cstdlib>
#include <escape/core/equilibrium.hpp>
#include <escape/core/linearization.hpp>
#include <escape/core/model_registry.hpp>
#include <escape/core/normal_form.hpp>
#include <iostream>
#include <map>
#include <string>

int main() {
  const escape::ModelEntry& ball = escape::find_model("ball");
  const std::map<std::string, std::string> overrides = {{"omega", "1"}};
  const escape::ParameterValues values = ball.resolve(overrides);
  const auto system = ball.make_system(values);

  const escape::State guess = escape::find_equilibrium(ball, values, "saddle").guess;
  const escape::Equilibrium saddle = escape::solve_equilibrium(*system, guess);
  const escape::Linearization linear = escape::linearize(*system, saddle.state);
  const escape::SaddleNormalForm normal_form = escape::compute_normal_form(linear);

  std::cout << "saddle at " << saddle.state.transpose() << '\n'
            << "lambda = " << normal_form.lambda << ", omega_p = " << normal_form.omega_p << '\n'
            << "symplectic error = " << normal_form.symplectic_error << '\n';
  return normal_form.symplectic_error <= 1e-12 ? EXIT_SUCCESS : EXIT_FAILURE;
}
