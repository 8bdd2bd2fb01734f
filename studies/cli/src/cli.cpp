#include "escape/cli/cli.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <new>
#include <sstream>
#include <string_view>

#include "escape/cli/command.hpp"
#include "escape/core/atomic_file.hpp"
#include "escape/core/model_plugin.hpp"
#include "escape/core/version.hpp"

namespace escape::cli {
namespace {

void print_usage(std::ostream& out) {
  out << "usage: escape [--plugin FILE]... [--output FILE] <command> [options]\n"
         "       escape <command> --help\n"
         "       escape --help | --version\n"
         "\n"
         "Escape and transition dynamics across index-1 saddles (Zhong & Ross).\n"
         "\n"
         "  --plugin FILE  load the models of a model plugin (a shared library built with the\n"
         "                 CMake function escape_add_model) before running the command;\n"
         "                 repeatable\n"
         "  --output FILE  write the command's output to FILE instead of standard output, all\n"
         "                 at once when the command ends: FILE is complete or, if the command\n"
         "                 is interrupted (Ctrl-C) or prints nothing, left as it was\n"
         "\n"
         "Commands:\n";
  std::size_t width = 0;
  for (const Command& command : commands()) {
    width = std::max(width, command.name.size());
  }
  for (const Command& command : commands()) {
    out << "  " << command.name << std::string(width - command.name.size() + 2, ' ')
        << command.summary << "\n";
  }
  out << "\n"
         "Exit status: 0 on success, 1 if the computation or the input values are rejected,\n"
         "2 for a malformed command line.\n";
}

void report(std::ostream& err, std::string_view message) {
  err << "escape: error: " << message << "\n";
}

// Loads the plugins of the leading `--plugin FILE` / `--plugin=FILE` arguments (and takes
// `--output FILE` among them into *output) and returns the index of the first argument after
// them. A missing file is a usage error; a file that is refused is a failure (PluginError).
std::size_t load_plugins(const std::vector<std::string>& args, std::string* output) {
  std::size_t i = 0;
  while (i < args.size()) {
    std::string path;
    if (args[i] == "--output" || args[i].rfind("--output=", 0) == 0) {
      if (args[i] == "--output" && i + 1 >= args.size()) throw UsageError("--output needs a file");
      const std::string file = args[i] == "--output" ? args[i + 1] : args[i].substr(9);
      if (file.empty()) throw UsageError("--output needs a file");
      if (!output->empty()) {
        throw UsageError("--output given twice ('" + *output + "' and '" + file +
                         "'): a command writes one file");
      }
      *output = file;
      i += args[i] == "--output" ? 2 : 1;
      continue;
    }
    if (args[i] == "--plugin") {
      if (i + 1 >= args.size()) throw UsageError("--plugin needs a file");
      path = args[i + 1];
      i += 2;
    } else if (args[i].rfind("--plugin=", 0) == 0) {
      path = args[i].substr(9);
      i += 1;
    } else {
      break;
    }
    try {
      load_model_plugin(path);
    } catch (const PluginError& e) {
      if (e.failure() == PluginFailure::kNotFound) throw UsageError(e.what());
      throw;
    }
  }
  return i;
}

int run_command(const std::vector<std::string>& args, std::size_t start, std::ostream& out,
                std::ostream& err, std::string& command_name);

// The exception being handled, reported on err; its exit code (usage error: 2, else 1).
int report_current_exception(std::ostream& err, const std::string& command_name) {
  try {
    throw;
  } catch (const UsageError& e) {
    report(err, e.what());
    err << "Try 'escape " << (command_name.empty() ? "" : command_name + " ")
        << "--help' for more information.\n";
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    report(err, "out of memory: " +
                    (command_name.empty() ? std::string("the command") : "escape " + command_name) +
                    " needed more memory than the machine gives; lower the counts asked for (rays, "
                    "points, orbits, mesh intervals, steps, grid values)");
    return kExitFailure;
  } catch (const std::exception& e) {
    report(err, e.what());
    return kExitFailure;
  } catch (...) {
    report(err, "unknown exception");
    return kExitFailure;
  }
}

}  // namespace

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string command_name;  // set once the command is known, for the usage hint
  try {
    std::string output;
    const std::size_t start = load_plugins(args, &output);
    if (output.empty()) {
      const int code = run_command(args, start, out, err, command_name);
      errno = 0;
      out.flush();
      if (out.fail()) {
        report(err, "cannot write standard output" +
                        (errno != 0 ? ": " + std::string(std::strerror(errno)) : std::string()));
        return kExitFailure;
      }
      return code;
    }
    // The output goes to the file in one piece when the command is done. The file is opened
    // first, so an unwritable path is refused before any work.
    AtomicFile file(output);
    std::ostringstream buffer;
    const int code = run_command(args, start, buffer, err, command_name);
    if (buffer.str().empty()) {
      file.discard();  // nothing printed: the file stays as it was
    } else {
      file.stream() << buffer.str();
      file.commit();
    }
    return code;
  } catch (...) {
    return report_current_exception(err, command_name);
  }
}

namespace {

// The command at args[start] with its arguments (plugins and --output already taken).
int run_command(const std::vector<std::string>& args, std::size_t start, std::ostream& out,
                std::ostream& err, std::string& command_name) {
  try {
    if (start == args.size()) {
      report(err, "no command given");
      print_usage(err);
      return kExitUsage;
    }
    const std::string& first = args[start];
    if (first == "--help" || first == "-h" || (first == "help" && args.size() == start + 1)) {
      print_usage(out);
      return kExitSuccess;
    }
    if (first == "--version") {
      out << "escape " << kVersion << "\n";
      return kExitSuccess;
    }
    if (first == "help") {  // escape help <command> == escape <command> --help
      const Command& command = find_command(args[start + 1]);
      command_name = command.name;
      const std::vector<std::string> help = {"--help"};
      return command.run(CommandContext{command, help, out, err});
    }
    if (!first.empty() && first.front() == '-') {
      throw UsageError("unknown option '" + first + "' (options go after the command)");
    }
    const Command& command = find_command(first);
    command_name = command.name;
    const std::vector<std::string> rest(args.begin() + static_cast<std::ptrdiff_t>(start) + 1,
                                        args.end());
    for (const std::string& arg : rest) {
      if (arg == "--plugin" || arg.rfind("--plugin=", 0) == 0) {
        throw UsageError("--plugin goes before the command: escape --plugin FILE " +
                         std::string(command.name) + " ...");
      }
      if (arg == "--output" || arg.rfind("--output=", 0) == 0) {
        throw UsageError("--output goes before the command: escape --output FILE " +
                         std::string(command.name) + " ...");
      }
    }
    return command.run(CommandContext{command, rest, out, err});
  } catch (...) {
    return report_current_exception(err, command_name);
  }
}

}  // namespace

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    args.emplace_back(argv[i]);
  }
  return run(args, out, err);
}

}  // namespace escape::cli
