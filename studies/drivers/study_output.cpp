#include "study_output.hpp"

#include <array>
#include <cstdio>
#include <ctime>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <variant>

#include "escape/core/format.hpp"

namespace escape::studies {
namespace {

// Runs a shell command and returns its standard output ("" on any failure).
std::string command_output(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    return out;
  }
  std::array<char, 256> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    out += buffer.data();
  }
  if (pclose(pipe) != 0) {
    return {};
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) {
    out.pop_back();
  }
  return out;
}

std::string git_command(const std::string& arguments) {
#ifdef ESCAPE_SOURCE_DIR
  std::string dir = ESCAPE_SOURCE_DIR;
  std::string quoted = "'";
  for (char c : dir) {
    quoted += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  }
  quoted += "'";
  return "git -C " + quoted + " " + arguments + " 2>/dev/null";
#else
  return "git " + arguments + " 2>/dev/null";
#endif
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::ostringstream out;
  out << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return out.str();
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> header)
    : path_(path), header_(std::move(header)), stream_(path) {
  if (header_.empty()) {
    throw std::invalid_argument("CsvWriter: empty header for " + path_.string());
  }
  if (!stream_) {
    throw std::runtime_error("CsvWriter: cannot open " + path_.string() + " for writing");
  }
  stream_ << std::setprecision(std::numeric_limits<double>::max_digits10);
  for (std::size_t i = 0; i < header_.size(); ++i) {
    stream_ << (i == 0 ? "" : ",") << header_[i];
  }
  stream_ << '\n';
}

template <class It>
void CsvWriter::write_row(It begin, It end, std::size_t count) {
  if (count != header_.size()) {
    throw std::invalid_argument("CsvWriter: row " + format_number(rows_ + 1) + " of " +
                                path_.string() + " has " + format_number(count) +
                                " values, the header has " + format_number(header_.size()));
  }
  bool first = true;
  for (It it = begin; it != end; ++it) {
    stream_ << (first ? "" : ",") << *it;
    first = false;
  }
  stream_ << '\n';
  if (!stream_) {
    throw std::runtime_error("CsvWriter: write to " + path_.string() + " failed");
  }
  ++rows_;
}

void CsvWriter::row(std::initializer_list<double> values) {
  write_row(values.begin(), values.end(), values.size());
}

void CsvWriter::row(const std::vector<double>& values) {
  write_row(values.begin(), values.end(), values.size());
}

StudyOutput::StudyOutput(std::string study, std::filesystem::path directory)
    : study_(std::move(study)),
      directory_(std::move(directory)),
      start_(std::chrono::steady_clock::now()) {
  std::filesystem::create_directories(directory_);
}

CsvWriter StudyOutput::csv(const std::string& filename, std::vector<std::string> header) {
  files_.push_back(filename);
  return CsvWriter(directory_ / filename, std::move(header));
}

double StudyOutput::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::filesystem::path StudyOutput::write_meta() {
  nlohmann::json meta = meta_;
  meta["study"] = study_;
  meta["git_revision"] = git_revision();
  meta["git_dirty"] = git_dirty();
  meta["created_utc"] = utc_now();
  meta["wall_time_seconds"] = elapsed_seconds();
  meta["files"] = files_;
  const std::filesystem::path path = directory_ / "meta.json";
  std::ofstream stream(path);
  stream << meta.dump(2) << '\n';
  if (!stream) {
    throw std::runtime_error("StudyOutput: cannot write " + path.string());
  }
  return path;
}

nlohmann::json to_json(const ParameterValues& values) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [name, value] : values.entries()) {
    std::visit([&](const auto& v) { out[name] = v; }, value);
  }
  return out;
}

double process_cpu_seconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

std::string git_revision() {
  const std::string revision = command_output(git_command("rev-parse HEAD"));
  return revision.empty() ? "unknown" : revision;
}

bool git_dirty() {
  return !command_output(git_command("status --porcelain --untracked-files=no")).empty();
}

}  // namespace escape::studies
