// escape sweep: one command run over a parameter grid, in shards (--shard, Slurm job arrays
// or mpirun ranks); escape sweep-merge: the shards' outputs joined into the one-process
// result.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "escape/cli/cli.hpp"
#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/progress_reporter.hpp"
#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"

#ifdef ESCAPE_HAVE_MPI
#include <boost/mpi/collectives.hpp>
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <boost/serialization/string.hpp>
#include <boost/serialization/vector.hpp>
#endif

namespace escape::cli {
namespace {

constexpr std::string_view kGridSyntax = "NAME=V1,V2,..., NAME=a:b:n or NAME=log:a:b:n";
// Checked before the values are made: one axis has at most this many, the whole grid at most
// kMaxGridPoints points.
constexpr long long kMaxAxisValues = 1'000'000;
constexpr std::size_t kMaxGridPoints = 100'000'000;

// The commands with an --energy option, which the grid names energy and h set.
bool has_energy_option(std::string_view command) {
  return command == "transition" || command == "boundary";
}

// The commands that print text unless given --json.
bool needs_json_flag(std::string_view command) {
  return command == "continue" || command == "lyapunov" || command == "impulse" ||
         command == "models";
}

bool is_energy_name(std::string_view name) {
  return name == "energy" || name == "h";
}

std::optional<double> parse_double(std::string_view text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

// A grid value in the JSON: a finite number as a number, anything else (a choice such as
// drag=external) as its text.
Json grid_value_json(const std::string& text) {
  const std::optional<double> value = parse_double(text);
  if (value && std::isfinite(*value)) return Json(*value);
  return Json(text);
}

std::vector<std::string> split(std::string_view text, char separator) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    out.emplace_back(text.substr(start, at == std::string_view::npos ? at : at - start));
    if (at == std::string_view::npos) return out;
    start = at + 1;
  }
}

// One --grid: a name and its values, as the text handed to the command and as JSON.
struct GridAxis {
  std::string name;
  std::vector<std::string> texts;
  Json values = Json::array();
};

GridAxis parse_grid(const std::string& spec) {
  const auto fail = [&](const std::string& why) {
    return UsageError("--grid '" + spec + "': " + why + " (expected " + std::string(kGridSyntax) +
                      ")");
  };
  const std::size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw fail("no NAME=");
  GridAxis axis;
  axis.name = spec.substr(0, eq);
  const std::string body = spec.substr(eq + 1);
  if (body.empty()) throw fail("no values");
  if (body.find(':') == std::string::npos) {
    for (const std::string& item : split(body, ',')) {
      if (item.empty()) throw fail("an empty value");
      axis.texts.push_back(item);
      axis.values.push_back(grid_value_json(item));
    }
    return axis;
  }
  const bool logarithmic = body.rfind("log:", 0) == 0;
  const std::vector<std::string> parts = split(logarithmic ? body.substr(4) : body, ':');
  if (parts.size() != 3) throw fail("a range has three fields a:b:n");
  const std::optional<double> a = parse_double(parts[0]);
  const std::optional<double> b = parse_double(parts[1]);
  const std::optional<long long> n = parse_integer(parts[2]);
  if (!a || !std::isfinite(*a)) throw fail("the start '" + parts[0] + "' is not a finite number");
  if (!b || !std::isfinite(*b)) throw fail("the end '" + parts[1] + "' is not a finite number");
  if (!n || *n < 2) throw fail("the count '" + parts[2] + "' is not an integer >= 2");
  if (*n > kMaxAxisValues) {
    throw fail("the count " + parts[2] + " is above the maximum " + format_number(kMaxAxisValues) +
               " values of one axis");
  }
  if (logarithmic && (*a <= 0.0 || *b <= 0.0)) {
    throw fail("a log range needs a > 0 and b > 0, got " + format_number(*a) + " and " +
               format_number(*b));
  }
  for (long long k = 0; k < *n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(*n - 1);
    double value = logarithmic ? std::exp(std::log(*a) + (std::log(*b) - std::log(*a)) * t)
                               : *a + (*b - *a) * t;
    if (k == 0) value = *a;  // the ends exactly as given
    if (k == *n - 1) value = *b;
    axis.texts.push_back(format_number(value));
    axis.values.push_back(value);
  }
  return axis;
}

// Which part of the grid this process computes: point k belongs to shard k mod count.
struct Shard {
  int index = 0;
  int count = 1;
};

Shard parse_shard(const std::string& text, const std::string& source) {
  const std::size_t slash = text.find('/');
  const std::optional<long long> i =
      slash == std::string::npos ? std::nullopt : parse_integer(text.substr(0, slash));
  const std::optional<long long> k =
      slash == std::string::npos ? std::nullopt : parse_integer(text.substr(slash + 1));
  if (!i || !k || *k < 1 || *i < 0 || *i >= *k || *k > 1000000000) {
    throw UsageError(source + " '" + text + "': expected i/K with 0 <= i < K");
  }
  return Shard{static_cast<int>(*i), static_cast<int>(*k)};
}

std::optional<std::string> environment(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return std::nullopt;
  return std::string(value);
}

// The shard of a Slurm job array task (index TASK_ID - TASK_MIN of TASK_COUNT), if any.
std::optional<Shard> slurm_shard() {
  const std::optional<std::string> id = environment("SLURM_ARRAY_TASK_ID");
  if (!id) return std::nullopt;
  const std::optional<std::string> count = environment("SLURM_ARRAY_TASK_COUNT");
  if (!count) {
    throw UsageError("SLURM_ARRAY_TASK_ID is " + *id +
                     " but SLURM_ARRAY_TASK_COUNT is not set; give --shard i/K");
  }
  const std::optional<long long> task = parse_integer(*id);
  const std::optional<std::string> min_text = environment("SLURM_ARRAY_TASK_MIN");
  const std::optional<long long> min = min_text ? parse_integer(*min_text) : 0;
  if (!task || !min) {
    throw UsageError("SLURM_ARRAY_TASK_ID '" + *id + "' or SLURM_ARRAY_TASK_MIN '" +
                     min_text.value_or("") + "' is not an integer");
  }
  return parse_shard(format_number(*task - *min) + "/" + *count,
                     "the Slurm array task (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / "
                     "SLURM_ARRAY_TASK_COUNT");
}

// The number of processes mpirun started, if this process is one of them (1 if not).
int mpirun_size() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE"}) {
    if (const std::optional<std::string> size = environment(name)) {
      const std::optional<long long> n = parse_integer(*size);
      if (n && *n >= 1) return static_cast<int>(*n);
    }
  }
  return 1;
}

// The sweep's description, shared by every shard of it.
struct Sweep {
  std::string command;
  std::vector<std::string> arguments;  // the command's own, as typed
  std::vector<GridAxis> grid;
  std::size_t points = 1;

  // The grid point k: the last --grid varies fastest.
  std::vector<std::size_t> indices(std::size_t k) const {
    std::vector<std::size_t> out(grid.size());
    for (std::size_t a = grid.size(); a-- > 0;) {
      out[a] = k % grid[a].texts.size();
      k /= grid[a].texts.size();
    }
    return out;
  }

  Json point(std::size_t k) const {
    const std::vector<std::size_t> at = indices(k);
    Json out = Json::object();
    for (std::size_t a = 0; a < grid.size(); ++a) out[grid[a].name] = grid[a].values[at[a]];
    return out;
  }

  std::vector<std::string> command_line(std::size_t k) const {
    const std::vector<std::size_t> at = indices(k);
    std::vector<std::string> out = {command};
    out.insert(out.end(), arguments.begin(), arguments.end());
    for (std::size_t a = 0; a < grid.size(); ++a) {
      const std::string& text = grid[a].texts[at[a]];
      if (is_energy_name(grid[a].name)) {
        out.push_back("--energy=" + text);
      } else {
        out.push_back("--set");
        out.push_back(grid[a].name + "=" + text);
      }
    }
    if (needs_json_flag(command) &&
        std::find(arguments.begin(), arguments.end(), "--json") == arguments.end()) {
      out.push_back("--json");
    }
    return out;
  }

  Json header(const Shard& shard) const {
    Json names = Json::array();
    Json values = Json::array();
    for (const GridAxis& axis : grid) {
      names.push_back(axis.name);
      values.push_back(axis.values);
    }
    return Json{{"command", command},
                {"arguments", arguments},
                {"grid", {{"names", names}, {"values", values}}},
                {"points", points},
                {"shard", {{"index", shard.index}, {"count", shard.count}}}};
  }
};

std::string describe_point(const Json& point) {
  std::string out;
  for (auto it = point.begin(); it != point.end(); ++it) {
    out += (out.empty() ? "" : ", ") + it.key() + "=" +
           (it->is_string() ? it->get<std::string>() : format_number(it->get<double>()));
  }
  return out;
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

bool failed(const Json& result) {
  return result["exit_code"] != 0 || result["output"].is_null();
}

// Runs grid point k in-process. The output is null unless the command printed JSON.
Json run_point(const Sweep& sweep, std::size_t k) {
  std::ostringstream out;
  std::ostringstream err;
  const int code = run(sweep.command_line(k), out, err);
  std::string error = err.str();
  Json output = nullptr;
  try {
    if (!out.str().empty()) output = Json::parse(out.str());
  } catch (const Json::parse_error&) {
    error += "escape sweep: the output is not JSON\n";
  }
  if (code == kExitSuccess && out.str().empty()) error += "escape sweep: no output\n";
  return Json{{"index", k},
              {"point", sweep.point(k)},
              {"exit_code", code},
              {"output", std::move(output)},
              {"error", error.empty() ? Json(nullptr) : Json(error)}};
}

Json run_shard(const Sweep& sweep, const Shard& shard, std::ostream& err,
               ProgressMode progress_mode = ProgressMode::kQuiet) {
  Json results = Json::array();
  const auto count = static_cast<std::size_t>(shard.count);
  const int total =
      static_cast<int>((sweep.points - static_cast<std::size_t>(shard.index) + count - 1) / count);
  ProgressReporter progress(err, progress_mode, "sweep points");
  for (std::size_t k = static_cast<std::size_t>(shard.index); k < sweep.points; k += count) {
    throw_if_cancelled();
    Json result = run_point(sweep, k);
    progress.update(static_cast<int>(results.size()) + 1, total);
    if (failed(result)) {
      err << "escape sweep: point " << k << " (" << describe_point(result["point"])
          << ") failed with exit code " << result["exit_code"].get<int>() << ": "
          << first_line(result["error"].is_string() ? result["error"].get<std::string>() : "")
          << "\n";
    }
    results.push_back(std::move(result));
  }
  progress.finish();
  return results;
}

bool any_failed(const Json& results) {
  return std::any_of(results.begin(), results.end(), [](const Json& r) { return failed(r); });
}

Sweep parse_sweep(const std::vector<std::string>& grid_specs,
                  const std::vector<std::string>& command_args) {
  if (command_args.empty()) throw UsageError("no command after '--' (escape sweep ... -- CMD ...)");
  Sweep sweep;
  sweep.command = command_args.front();
  if (sweep.command == "sweep" || sweep.command == "sweep-merge") {
    throw UsageError("escape sweep cannot run '" + sweep.command + "'");
  }
  find_command(sweep.command);  // UsageError listing the valid commands
  sweep.arguments.assign(command_args.begin() + 1, command_args.end());
  for (const std::string& arg : sweep.arguments) {
    if (arg == "--csv" || arg == "--help" || arg == "-h") {
      throw UsageError("escape sweep collects JSON: '" + arg + "' is not allowed in the command");
    }
  }
  if (grid_specs.empty()) throw UsageError("escape sweep needs at least one --grid");
  for (const std::string& spec : grid_specs) {
    GridAxis axis = parse_grid(spec);
    for (const GridAxis& other : sweep.grid) {
      if (other.name == axis.name || (is_energy_name(other.name) && is_energy_name(axis.name))) {
        throw UsageError("--grid '" + spec + "': " + axis.name + " is already in the grid" +
                         (other.name == axis.name ? "" : " as " + other.name));
      }
    }
    if (is_energy_name(axis.name)) {
      if (!has_energy_option(sweep.command)) {
        throw UsageError("--grid '" + spec + "': " + axis.name + " sets --energy, which escape " +
                         sweep.command + " does not have (transition and boundary do)");
      }
      for (const std::string& arg : sweep.arguments) {
        if (arg == "--energy" || arg.rfind("--energy=", 0) == 0) {
          throw UsageError("--grid '" + spec + "' sets --energy: remove --energy from the command");
        }
      }
    }
    if (axis.texts.size() > kMaxGridPoints / sweep.points) {
      throw UsageError("--grid '" + spec + "': the grid has more than " +
                       format_number(kMaxGridPoints) + " points");
    }
    sweep.points *= axis.texts.size();
    sweep.grid.push_back(std::move(axis));
  }
  return sweep;
}

// The whole sweep under mpirun: rank r runs shard r / size, rank 0 prints the merged result.
int run_mpi(const Sweep& sweep, int size, const CommandContext& context, JsonStyle style) {
#ifdef ESCAPE_HAVE_MPI
  (void)size;  // the communicator says it again
  const boost::mpi::environment environment;
  const boost::mpi::communicator world;
  const Json mine = run_shard(sweep, Shard{world.rank(), world.size()}, context.err);
  const std::string text = mine.dump(-1, ' ', false, Json::error_handler_t::replace);
  bool failure = false;
  if (world.rank() == 0) {
    std::vector<std::string> all;
    boost::mpi::gather(world, text, all, 0);
    std::vector<Json> results(sweep.points);
    for (const std::string& part : all) {
      for (Json& result : Json::parse(part)) {
        const auto k = result["index"].get<std::size_t>();
        results[k] = std::move(result);
      }
    }
    Json document = {{"sweep", sweep.header(Shard{})}, {"results", results}};
    failure = any_failed(document["results"]);
    write_json(context.out, document, style);
  } else {
    boost::mpi::gather(world, text, 0);
  }
  boost::mpi::broadcast(world, failure, 0);
  return failure ? kExitFailure : kExitSuccess;
#else
  (void)sweep;
  (void)context;
  (void)style;
  throw UsageError("started by mpirun with " + format_number(size) +
                   " processes, but this escape has no MPI built in (Boost.MPI was not found "
                   "at configure time): give each process --shard i/K instead");
#endif
}

// --- sweep-merge ---------------------------------------------------------------------------

struct ShardFile {
  std::string path;
  Json document;
  Shard shard;
};

ShardFile read_shard_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  ShardFile file{path, Json(), Shard{}};
  try {
    file.document = Json::parse(text.str());
  } catch (const Json::parse_error& e) {
    throw std::invalid_argument("'" + path + "' is not JSON: " + e.what());
  }
  const Json& d = file.document;
  const auto is_count = [](const Json& j) {
    return j.is_number_integer() && j.get<long long>() >= 0;
  };
  if (!d.is_object() || !d.contains("sweep") || !d.contains("results") ||
      !d["results"].is_array() || !d["sweep"].is_object() || !d["sweep"].contains("shard") ||
      !d["sweep"].contains("points") || !is_count(d["sweep"]["points"]) ||
      !d["sweep"]["shard"].is_object() || !is_count(d["sweep"]["shard"].value("index", Json())) ||
      !is_count(d["sweep"]["shard"].value("count", Json()))) {
    throw std::invalid_argument("'" + path +
                                "' is not the output of escape sweep (no sweep header with "
                                "points and shard {index, count}, or no results)");
  }
  file.shard =
      Shard{d["sweep"]["shard"]["index"].get<int>(), d["sweep"]["shard"]["count"].get<int>()};
  if (file.shard.count < 1 || file.shard.index >= file.shard.count) {
    throw std::invalid_argument("'" + path + "' has the invalid shard " +
                                format_number(file.shard.index) + "/" +
                                format_number(file.shard.count));
  }
  return file;
}

std::string shard_name(const Shard& shard) {
  return format_number(shard.index) + "/" + format_number(shard.count);
}

// Up to 10 indices, then how many more.
std::string list_indices(const std::vector<std::size_t>& indices) {
  std::string out;
  for (std::size_t i = 0; i < indices.size() && i < 10; ++i) {
    out += (i == 0 ? "" : ", ") + format_number(indices[i]);
  }
  if (indices.size() > 10) out += " and " + format_number(indices.size() - 10) + " more";
  return out;
}

Json merge_shards(const std::vector<ShardFile>& files, std::ostream& err, bool& failure) {
  const ShardFile& first = files.front();
  Json header = first.document["sweep"];
  header.erase("shard");
  const int count = first.shard.count;
  std::map<int, std::string> shard_files;
  for (const ShardFile& file : files) {
    Json other = file.document["sweep"];
    other.erase("shard");
    if (other != header) {
      std::string key = "header";
      for (auto it = header.begin(); it != header.end(); ++it) {
        if (!other.contains(it.key()) || other[it.key()] != *it) {
          key = it.key();
          break;
        }
      }
      throw std::invalid_argument("'" + file.path + "' and '" + first.path +
                                  "' are shards of different sweeps (their " + key + " differ)");
    }
    if (file.shard.count != count) {
      throw std::invalid_argument("'" + file.path + "' is shard " + shard_name(file.shard) +
                                  " but '" + first.path + "' is shard " + shard_name(first.shard) +
                                  ": shards of one merge split the grid the same way");
    }
    const auto [it, inserted] = shard_files.emplace(file.shard.index, file.path);
    if (!inserted) {
      throw std::invalid_argument("shard " + shard_name(file.shard) + " is given twice: '" +
                                  it->second + "' and '" + file.path + "'");
    }
  }

  const auto points = header["points"].get<std::size_t>();
  std::vector<Json> results(points);
  std::vector<const ShardFile*> source(points, nullptr);
  for (const ShardFile& file : files) {
    for (const Json& result : file.document["results"]) {
      const Json index = result.value("index", Json());
      if (!index.is_number_integer() || index.get<long long>() < 0 ||
          index.get<std::size_t>() >= points) {
        throw std::invalid_argument("'" + file.path + "' has a result with index " + index.dump() +
                                    ", not a point of the grid (0 to " + format_number(points) +
                                    " - 1)");
      }
      const auto k = index.get<std::size_t>();
      if (static_cast<int>(k % static_cast<std::size_t>(count)) != file.shard.index) {
        throw std::invalid_argument(
            "'" + file.path + "' (shard " + shard_name(file.shard) + ") has point " +
            format_number(k) + ", which belongs to shard " +
            format_number(k % static_cast<std::size_t>(count)) + "/" + format_number(count));
      }
      if (source[k] != nullptr) {
        throw std::invalid_argument("point " + format_number(k) + " is in '" + source[k]->path +
                                    "' and again in '" + file.path + "'");
      }
      source[k] = &file;
      results[k] = result;
    }
  }
  std::map<int, std::vector<std::size_t>> missing;  // by shard
  for (std::size_t k = 0; k < points; ++k) {
    if (source[k] == nullptr)
      missing[static_cast<int>(k % static_cast<std::size_t>(count))].push_back(k);
  }
  if (!missing.empty()) {
    std::string message = "the shards do not cover the grid:";
    for (const auto& [shard, indices] : missing) {
      const auto it = shard_files.find(shard);
      message += " points " + list_indices(indices) + " of shard " + format_number(shard) + "/" +
                 format_number(count) +
                 (it == shard_files.end() ? " (no file is that shard)"
                                          : " (missing from '" + it->second + "')") +
                 ";";
    }
    message += " rerun a shard with escape sweep --shard i/K ...";
    throw std::invalid_argument(message);
  }
  failure = false;
  for (std::size_t k = 0; k < points; ++k) {
    if (!failed(results[k])) continue;
    failure = true;
    err << "escape sweep-merge: point " << k << " (" << describe_point(results[k]["point"])
        << ") failed with exit code " << results[k]["exit_code"].dump() << " in '"
        << source[k]->path << "': rerun it alone with --shard " << shard_name(source[k]->shard)
        << "\n";
  }
  Json sweep = first.document["sweep"];
  sweep["shard"] = Json{{"index", 0}, {"count", 1}};
  return Json{{"sweep", sweep}, {"results", results}};
}

}  // namespace

int run_sweep(const CommandContext& context) {
  const auto separator = std::find(context.args.begin(), context.args.end(), "--");
  const std::vector<std::string> own(context.args.begin(), separator);
  const std::vector<std::string> command_args(
      separator == context.args.end() ? separator : separator + 1, context.args.end());

  std::vector<std::string> grid_specs;
  std::string shard_text;
  bool quiet = false;
  OutputArguments output;
  po::options_description options("Sweep options");
  options.add_options()("grid", po::value(&grid_specs)->composing()->value_name("SPEC"),
                        "a grid axis: NAME=V1,V2,..., NAME=a:b:n (n values from a to b, evenly "
                        "spaced) or NAME=log:a:b:n (evenly spaced in log); repeatable, the "
                        "points are the Cartesian product (at most 1000000 values per axis, "
                        "100000000 points)")(
      "shard", po::value(&shard_text)->value_name("i/K"),
      "compute only shard i of K (the points k with k mod K = i); default: the Slurm array "
      "task, the mpirun rank, or the whole grid")(
      "quiet", po::bool_switch(&quiet),
      "no progress on standard error (by default: a live line on a terminal, else a one-line "
      "summary of the points when they are done)");
  const CommandContext own_context{context.command, own, context.out, context.err};
  if (!parse_command_line(own_context, {options, output_options(output)})) return kExitSuccess;
  if (separator == context.args.end()) {
    throw UsageError("no command: escape sweep --grid NAME=V1,V2 ... -- CMD [its options]");
  }
  const Sweep sweep = parse_sweep(grid_specs, command_args);

  std::optional<Shard> shard;
  if (!shard_text.empty()) {
    shard = parse_shard(shard_text, "--shard");
  } else {
    shard = slurm_shard();
  }
  if (!shard) {
    const int size = mpirun_size();
    if (size > 1) return run_mpi(sweep, size, context, output.style());
    shard = Shard{};
  }
  const Json results = run_shard(sweep, *shard, context.err, progress_mode(context, quiet));
  write_json(context.out, Json{{"sweep", sweep.header(*shard)}, {"results", results}},
             output.style());
  return any_failed(results) ? kExitFailure : kExitSuccess;
}

int run_sweep_merge(const CommandContext& context) {
  bool compact = false;
  std::vector<std::string> paths;
  for (const std::string& arg : context.args) {
    if (arg == "--help" || arg == "-h") {
      context.out << "usage: escape sweep-merge [--compact] FILE...\n\n"
                  << context.command.summary << "\n\n"
                  << context.command.details;
      return kExitSuccess;
    }
    if (arg == "--compact") {
      compact = true;
    } else if (arg.rfind("-", 0) == 0 && arg.size() > 1) {
      throw UsageError("unknown option '" + arg + "'");
    } else {
      paths.push_back(arg);
    }
  }
  if (paths.empty()) throw UsageError("no shard files given");
  std::vector<ShardFile> files;
  for (const std::string& path : paths) files.push_back(read_shard_file(path));
  bool failure = false;
  const Json merged = merge_shards(files, context.err, failure);
  write_json(context.out, merged, compact ? JsonStyle::kCompact : JsonStyle::kPretty);
  return failure ? kExitFailure : kExitSuccess;
}

}  // namespace escape::cli
