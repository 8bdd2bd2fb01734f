#include "escape/cli/options.hpp"

#include <charconv>
#include <cstddef>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "escape/core/format.hpp"
#include "escape/core/model_system.hpp"

namespace escape::cli {
namespace {

std::string model_names() {
  std::string out;
  for (const ModelEntry& entry : model_registry()) {
    out += (out.empty() ? "" : ", ") + entry.name;
  }
  return out;
}

po::options_description general_options() {
  po::options_description general("General options");
  general.add_options()("help,h", "print this help and exit");
  return general;
}

bool is_negative_number(const std::string& text) {
  if (text.size() < 2 || text.front() != '-') return false;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Boost reads the "-1" of "--energy -1" as an option, not as the value; rewrite a negative
// number that follows an option taking a value as "--energy=-1". Nothing after "--".
std::vector<std::string> join_negative_values(const std::vector<std::string>& args,
                                              const po::options_description& options) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      out.insert(out.end(), args.begin() + static_cast<std::ptrdiff_t>(i), args.end());
      break;
    }
    const po::option_description* option =
        (arg.size() > 2 && arg.rfind("--", 0) == 0 && arg.find('=') == std::string::npos)
            ? options.find_nothrow(arg.substr(2), false)
            : nullptr;
    if (option != nullptr && option->semantic()->max_tokens() > 0 && i + 1 < args.size() &&
        is_negative_number(args[i + 1])) {
      out.push_back(arg + "=" + args[i + 1]);
      ++i;
      continue;
    }
    out.push_back(arg);
  }
  return out;
}

}  // namespace

std::optional<po::variables_map> parse_command_line(const CommandContext& context,
                                                    const OptionGroups& groups) {
  po::options_description all;
  for (const auto& group : groups) {
    all.add(group);
  }
  const po::options_description general = general_options();
  all.add(general);
  // Positional arguments are collected into a hidden option and rejected with a message
  // that names them (Boost's own message does not).
  all.add_options()("positional-argument", po::value<std::vector<std::string>>());
  po::positional_options_description positional;
  positional.add("positional-argument", -1);

  po::variables_map vm;
  try {
    // No abbreviated option names: they would change meaning as options are added.
    const int style =
        po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    po::store(po::command_line_parser(join_negative_values(context.args, all))
                  .options(all)
                  .positional(positional)
                  .style(style)
                  .run(),
              vm);
    if (vm.count("help") != 0) {
      const Command& command = context.command;
      context.out << "usage: escape " << command.name << " [options]\n\n"
                  << command.summary << "\n";
      for (const auto& group : groups) {
        context.out << "\n" << group;
      }
      context.out << "\n" << general;
      if (!command.details.empty()) {
        context.out << "\n" << command.details;
      }
      return std::nullopt;
    }
    if (vm.count("positional-argument") != 0) {
      throw UsageError("unexpected argument '" +
                       vm["positional-argument"].as<std::vector<std::string>>().front() + "'");
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
  return vm;
}

po::options_description model_options(ModelArguments& arguments) {
  const std::string model_help = "model name (one of: " + model_names() + "; see `escape models`)";
  po::options_description options("Model options");
  auto add = options.add_options();
  add("model", po::value(&arguments.model)->required()->value_name("M"), model_help.c_str());
  add("set", po::value(&arguments.settings)->composing()->value_name("k=v"),
      "set parameter k to v (repeatable; the last value given for k wins); the others keep "
      "their defaults");
  add("equilibrium", po::value(&arguments.equilibrium)->value_name("NAME"),
      "named equilibrium of the model (default: the model's first)");
  return options;
}

void merge_from_option(const std::string& from, ModelArguments& arguments) {
  if (from.empty()) return;
  if (!arguments.equilibrium.empty() && arguments.equilibrium != from) {
    throw UsageError("--from " + from + " and --equilibrium " + arguments.equilibrium +
                     " name different equilibria (--from is the same option as --equilibrium)");
  }
  arguments.equilibrium = from;
}

std::map<std::string, std::string> parse_settings(const std::vector<std::string>& settings) {
  std::map<std::string, std::string> overrides;
  for (const std::string& item : settings) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw UsageError("--set expects name=value, got '" + item + "'");
    }
    overrides[item.substr(0, eq)] = item.substr(eq + 1);
  }
  return overrides;
}

ModelSetup setup_model(const ModelArguments& arguments) {
  ModelSetup setup;
  setup.entry = &find_model(arguments.model);
  const ModelEntry& entry = *setup.entry;
  setup.values = entry.resolve(parse_settings(arguments.settings));
  setup.system = entry.make_system(setup.values);
  if (arguments.equilibrium.empty()) {
    const auto equilibria = entry.equilibria(setup.values);
    if (equilibria.empty()) {
      throw std::invalid_argument("model '" + entry.name + "' has no named equilibria");
    }
    setup.equilibrium = find_equilibrium(entry, setup.values, equilibria.front().name);
  } else {
    setup.equilibrium = find_equilibrium(entry, setup.values, arguments.equilibrium);
  }
  return setup;
}

po::options_description output_options(OutputArguments& arguments) {
  po::options_description options("Output options");
  options.add_options()("compact", po::bool_switch(&arguments.compact),
                        "print the JSON on a single line");
  return options;
}

}  // namespace escape::cli
