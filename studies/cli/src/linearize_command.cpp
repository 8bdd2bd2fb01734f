// escape linearize: equilibrium -> linearization -> symplectic normal form, as JSON, for a
// model of any number of degrees of freedom (one normal form, core/symplectic_normal_form.hpp).

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape::cli {
namespace {

// The spectrum of A = M + D at the saddle, the same keys in every dimension: the
// classification (type, saddle, damped), the rates, the stable spectrum (real rates, one of
// each focus pair), the left eigenvectors n (of beta1) and m (of -beta2) and the eigenvectors
// u1, u2. `type` and `description` are the spectrum's words, e.g. "saddle x focus^2".
Json damped_json(const DampedSpectrum& d) {
  Json foci = Json::array();
  for (const auto& f : d.foci) foci.push_back(Json::array({f.real(), f.imag()}));
  return Json{{"type", d.description},
              {"saddle", d.saddle},
              {"damped", d.damped},
              {"beta1", d.beta1},
              {"beta2", d.beta2},
              {"stable_real", d.stable_real},
              {"foci", foci},
              {"description", d.description},
              {"unstable_left", json_matrix(d.unstable_left)},
              {"stable_left", json_matrix(d.stable_left)},
              {"unstable", json_matrix(d.unstable)},
              {"stable", json_matrix(d.stable)}};
}

// The keys that hold in any number of degrees of freedom, from the N-DOF normal form: all
// centre frequencies, their Krein signatures and the damping's coupling of the saddle plane
// to each centre plane (centre k = 2 .. N, the mode of omega_k).
void add_n_dof_keys(Json& out, const SymplecticNormalForm& n) {
  out["omegas"] = n.omegas;
  out["krein_signs"] = n.krein_signs;
  Json blocks = Json::array();
  for (int k = 1; k < n.degrees_of_freedom; ++k) {
    const bool coupled =
        std::find(n.coupled_centers.begin(), n.coupled_centers.end(), k) != n.coupled_centers.end();
    blocks.push_back({{"center", k + 1},
                      {"omega", n.omegas[k - 1]},
                      {"size", n.coupling[k]},
                      {"coupled", coupled}});
  }
  out["coupling_blocks"] = blocks;
}

// model, parameters and the equilibrium as solved.
Json linearize_header(const ModelSetup& setup, const Eigen::VectorXd& state,
                      const EquilibriumSummary& summary) {
  Json out = Json::object();
  out["model"] = setup.entry->name;
  out["parameters"] = json_parameters(setup.values);
  out["equilibrium"] = Json{
      {"name", setup.equilibrium.name},
      {"description", setup.equilibrium.description},
      {"coordinates", setup.entry->coordinate_names},
      {"guess", json_matrix(setup.equilibrium.guess)},
      {"state", json_matrix(state)},
      {"summary", json_equilibrium_summary(summary)},
  };
  return out;
}

// The linearization's and the normal form's matrices and errors.
void add_matrices(Json& out, const Linearization& lin, const SymplecticNormalForm& nf) {
  out["hessian"] = json_matrix(lin.hessian);
  out["M"] = json_matrix(lin.M);
  out["D"] = json_matrix(lin.D);
  out["A"] = json_matrix(lin.A);
  out["hamiltonian_defect"] = lin.hamiltonian_defect;
  out["C"] = json_matrix(nf.C);
  out["C_inverse"] = json_matrix(nf.C_inverse);
  out["Lambda"] = json_matrix(nf.Lambda);
  out["Delta"] = json_matrix(nf.Delta);
  out["coupled"] = nf.coupled;
  out["coupling_size"] = nf.coupling_size;
  out["symplectic_error"] = nf.symplectic_error;
  out["normal_form_error"] = nf.normal_form_error;
}

// The spectrum of A = M + D, ordered by decreasing real part (then imaginary part).
Eigen::VectorXcd damped_eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return Eigen::Map<const Eigen::VectorXcd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A saddle of any number of degrees of freedom: lambda, omega_p (the first centre frequency),
// the matrices, the errors, the damped spectrum and the keys of N centre planes.
Json linearize_json(const ModelSetup& setup, const Saddle& saddle) {
  const Linearization& lin = saddle.linearization;
  const SymplecticNormalForm& nf = saddle.normal_form;
  Json out = linearize_header(setup, saddle.state(), saddle.equilibrium.summary);
  out["eigenvalues_M"] = json_complex_array(nf.eigenvalues_M);
  out["eigenvalues_A"] = json_complex_array(damped_eigenvalues(lin.A));
  out["lambda"] = nf.lambda;
  out["omega_p"] = nf.omegas.front();
  add_matrices(out, lin, nf);
  out["damped"] = damped_json(nf.damped);
  add_n_dof_keys(out, nf);
  return out;
}

}  // namespace

int run_linearize(const CommandContext& context) {
  ModelArguments model;
  OutputArguments output;
  if (!parse_command_line(context, {model_options(model), output_options(output)})) {
    return kExitSuccess;  // --help printed
  }

  const ModelSetup setup = setup_model(model);
  const Saddle saddle = analyze_saddle(*setup.system, setup.equilibrium.guess);
  write_json(context.out, linearize_json(setup, saddle), output.style());
  return kExitSuccess;
}

}  // namespace escape::cli
