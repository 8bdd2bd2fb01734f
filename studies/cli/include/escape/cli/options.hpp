#pragma once
// Command-line parsing shared by the subcommands (Boost.Program_options): --help handling
// and usage text, the model selection (--model, --set k=v, --equilibrium) and the JSON
// output style (--compact).

#include <boost/program_options.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/core/dynamical_system.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/parameters.hpp"

namespace escape::cli {

namespace po = boost::program_options;

// Option groups of a command, each with a caption ("Model options", ...), shown in order.
using OptionGroups = std::vector<po::options_description>;

// Parses context.args against the groups, to which --help is added, and stores the
// values into the variables the options point to. Positional arguments are rejected. A
// negative number after an option that takes a value is its value ("--energy -1").
// Returns std::nullopt after printing the usage on context.out if --help was given;
// throws UsageError for an invalid command line (unknown option, missing required
// option, bad value).
std::optional<po::variables_map> parse_command_line(const CommandContext& context,
                                                    const OptionGroups& groups);

// --model M, --set k=v (repeatable), --equilibrium NAME.
struct ModelArguments {
  std::string model;
  std::vector<std::string> settings;  // "name=value" exactly as typed
  std::string equilibrium;            // empty: the model's first named equilibrium
};

po::options_description model_options(ModelArguments& arguments);

// A command's --from NAME, another name for --equilibrium: sets arguments.equilibrium.
// Throws UsageError when both are given with different names (the same name twice is fine).
void merge_from_option(const std::string& from, ModelArguments& arguments);

// "k=v" assignments to a name -> text map. The text after the first '=' is the value; a
// repeated name keeps its last value. Throws UsageError for an item without '=' or with
// an empty name.
std::map<std::string, std::string> parse_settings(const std::vector<std::string>& settings);

// The model with resolved parameters, its system and the selected named equilibrium (not
// yet solved). Unknown model, parameter or equilibrium names and invalid values raise
// std::invalid_argument from the library, with the valid names in the message.
struct ModelSetup {
  const ModelEntry* entry = nullptr;
  ParameterValues values;
  std::unique_ptr<DynamicalSystem> system;  // for every model
  NamedEquilibrium equilibrium;

  int degrees_of_freedom() const { return entry->degrees_of_freedom; }
};

ModelSetup setup_model(const ModelArguments& arguments);

// --compact.
struct OutputArguments {
  bool compact = false;

  JsonStyle style() const { return compact ? JsonStyle::kCompact : JsonStyle::kPretty; }
};

po::options_description output_options(OutputArguments& arguments);

}  // namespace escape::cli
