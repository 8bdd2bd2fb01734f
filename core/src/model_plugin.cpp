#include "escape/core/model_plugin.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <link.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "escape/core/format.hpp"

namespace escape {
namespace {

using EntryPoint = const EscapeModelPluginInfo* (*)();

std::string quoted(const char* text) {
  return text == nullptr ? "(none)" : std::string(text);
}

// The ELF identification of the libraries this process can load.
#if defined(__x86_64__)
constexpr int kHostMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kHostMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr int kHostMachine = EM_386;
#elif defined(__arm__)
constexpr int kHostMachine = EM_ARM;
#elif defined(__riscv)
constexpr int kHostMachine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr int kHostMachine = EM_PPC64;
#elif defined(__s390x__)
constexpr int kHostMachine = EM_S390;
#else
constexpr int kHostMachine = -1;  // not checked: dlopen refuses a foreign machine itself
#endif
constexpr unsigned char kHostClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
constexpr unsigned char kHostByteOrder =
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;

std::string machine_name(int machine) {
  switch (machine) {
    case EM_X86_64:
      return "x86-64";
    case EM_386:
      return "32-bit x86";
    case EM_AARCH64:
      return "AArch64";
    case EM_ARM:
      return "32-bit ARM";
    case EM_RISCV:
      return "RISC-V";
    case EM_PPC64:
      return "64-bit PowerPC";
    case EM_S390:
      return "s390";
    default:
      return "ELF machine " + format_number(machine);
  }
}

std::string bytes(std::uint64_t n) {
  return format_number(static_cast<double>(n)) + " bytes";
}

// Reads `count` records of type T at `offset` of the file.
template <class T>
std::vector<T> read_records(std::ifstream& in, std::uint64_t offset, std::size_t count) {
  std::vector<T> records(count);
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(records.data()), static_cast<std::streamsize>(count * sizeof(T)));
  if (!in) throw std::runtime_error("cannot be read");
  return records;
}

// What makes the file unfit for dlopen, which maps its segments without checking them
// against the file's size (a truncated library is a SIGBUS on the first page past the end,
// not an error); empty when nothing does. Checks the ELF header against this process and
// that every header, segment and section the file declares lies within it.
std::string elf_problem(const std::string& path) {
  std::error_code error;
  const std::uint64_t size = std::filesystem::file_size(path, error);
  if (error) return "its size cannot be read: " + error.message();
  std::ifstream in(path, std::ios::binary);
  if (!in) return "it cannot be opened for reading";
  unsigned char ident[EI_NIDENT] = {};
  in.read(reinterpret_cast<char*>(ident), EI_NIDENT);
  if (size < SELFMAG || std::memcmp(ident, ELFMAG, SELFMAG) != 0) {
    return "it is not an ELF file (it does not start with the ELF magic number)";
  }
  if (size < EI_NIDENT) return "it is truncated: " + bytes(size) + ", not even an ELF header";
  if (ident[EI_CLASS] != kHostClass) {
    return std::string("it is a ") + (ident[EI_CLASS] == ELFCLASS32 ? "32" : "64") +
           "-bit library, this escape is " + (kHostClass == ELFCLASS32 ? "32" : "64") + "-bit";
  }
  if (ident[EI_DATA] != kHostByteOrder) {
    return "its byte order is not this machine's";
  }
  if (ident[EI_VERSION] != EV_CURRENT) {
    return "its ELF version is " + format_number(ident[EI_VERSION]) + ", not " +
           format_number(EV_CURRENT);
  }
  using Header = ElfW(Ehdr);
  using Segment = ElfW(Phdr);
  using Section = ElfW(Shdr);
  if (size < sizeof(Header)) {
    return "it is truncated: " + bytes(size) + ", shorter than its ELF header (" +
           bytes(sizeof(Header)) + ")";
  }
  try {
    const Header header = read_records<Header>(in, 0, 1).front();
    if (header.e_type != ET_DYN) {
      return std::string("it is an ELF ") +
             (header.e_type == ET_EXEC  ? "executable"
              : header.e_type == ET_REL ? "object file (.o)"
                                        : "file of type " + format_number(header.e_type)) +
             ", not a shared library (build it with the CMake function escape_add_model)";
    }
    if (kHostMachine >= 0 && header.e_machine != kHostMachine) {
      return "it is built for " + machine_name(header.e_machine) + ", this escape runs on " +
             machine_name(kHostMachine);
    }
    // [offset, offset + length) within the file, without overflow.
    const auto within = [size](std::uint64_t offset, std::uint64_t length) {
      return offset <= size && length <= size - offset;
    };
    const auto truncated = [size](const std::string& what, std::uint64_t end) {
      return "it is truncated: " + what + " at byte " + format_number(static_cast<double>(end)) +
             ", the file has " + bytes(size);
    };
    if (header.e_phnum == 0) return "it has no program headers (nothing to load)";
    if (header.e_phentsize != sizeof(Segment)) {
      return "its program headers are " + bytes(header.e_phentsize) + " each, expected " +
             bytes(sizeof(Segment));
    }
    const std::uint64_t segments_length = std::uint64_t{header.e_phnum} * sizeof(Segment);
    if (!within(header.e_phoff, segments_length)) {
      return truncated("its program headers end", header.e_phoff + segments_length);
    }
    const auto segments = read_records<Segment>(in, header.e_phoff, header.e_phnum);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const Segment& s = segments[i];
      if (!within(s.p_offset, s.p_filesz)) {
        return truncated("its segment " + format_number(static_cast<double>(i)) +
                             (s.p_type == PT_LOAD ? " (loadable)" : "") + " ends",
                         s.p_offset + s.p_filesz);
      }
    }
    if (header.e_shoff != 0) {
      if (header.e_shentsize != sizeof(Section)) {
        return "its section headers are " + bytes(header.e_shentsize) + " each, expected " +
               bytes(sizeof(Section));
      }
      if (!within(header.e_shoff, sizeof(Section))) {
        return truncated("its section headers end", header.e_shoff + sizeof(Section));
      }
      // More than SHN_LORESERVE sections: the count is in the first header's sh_size.
      const std::uint64_t count =
          header.e_shnum != 0 ? header.e_shnum
                              : read_records<Section>(in, header.e_shoff, 1).front().sh_size;
      if (count > size / sizeof(Section) || !within(header.e_shoff, count * sizeof(Section))) {
        return truncated("its section headers end", header.e_shoff + count * sizeof(Section));
      }
      const auto sections =
          read_records<Section>(in, header.e_shoff, static_cast<std::size_t>(count));
      for (std::size_t i = 0; i < sections.size(); ++i) {
        const Section& s = sections[i];
        if (s.sh_type != SHT_NOBITS && s.sh_type != SHT_NULL && !within(s.sh_offset, s.sh_size)) {
          return truncated("its section " + format_number(static_cast<double>(i)) + " ends",
                           s.sh_offset + s.sh_size);
        }
      }
    }
  } catch (const std::runtime_error& e) {
    return std::string("its headers ") + e.what();
  }
  return {};
}

// The segments of a loaded library, to check that what it hands over lies in it: its entry
// point and functions in its code, its data in its readable memory.
class LoadedImage {
 public:
  explicit LoadedImage(void* handle) {
    link_map* map = nullptr;
    if (dlinfo(handle, RTLD_DI_LINKMAP, &map) != 0 || map == nullptr) return;
    base_ = map->l_addr;
    name_ = map->l_name == nullptr ? "" : map->l_name;
    dl_iterate_phdr(&LoadedImage::collect, this);
  }

  // How many bytes from `address` on lie in one loaded segment with all of `flags` (0: none).
  std::size_t extent(const void* address, ElfW(Word) flags) const {
    const auto at = reinterpret_cast<std::uintptr_t>(address);
    for (const ElfW(Phdr) & s : segments_) {
      if (s.p_type != PT_LOAD || (s.p_flags & flags) != flags) continue;
      const std::uintptr_t start = base_ + s.p_vaddr;
      if (at >= start && at - start < s.p_memsz) return s.p_memsz - (at - start);
    }
    return 0;
  }
  bool contains(const void* address, std::size_t length, ElfW(Word) flags) const {
    return extent(address, flags) >= length;
  }
  bool contains_code(const void* address) const { return contains(address, 1, PF_X); }
  // A NUL-terminated string in the library's readable memory.
  bool contains_string(const char* text) const {
    const std::size_t n = text == nullptr ? 0 : extent(text, PF_R);
    return n > 0 && std::memchr(text, '\0', n) != nullptr;
  }

 private:
  static int collect(dl_phdr_info* info, std::size_t, void* data) {
    auto* self = static_cast<LoadedImage*>(data);
    if (info->dlpi_addr != self->base_ || info->dlpi_name == nullptr ||
        self->name_ != info->dlpi_name) {
      return 0;
    }
    self->segments_.assign(info->dlpi_phdr, info->dlpi_phdr + info->dlpi_phnum);
    return 1;
  }

  ElfW(Addr) base_ = 0;
  std::string name_;
  std::vector<ElfW(Phdr)> segments_;
};

// Why the entry point `symbol` of the library cannot be called; empty when it can.
std::string entry_point_problem(const LoadedImage& image, void* symbol) {
  Dl_info info{};
  void* found = nullptr;
  if (dladdr1(symbol, &info, &found, RTLD_DL_SYMENT) != 0 && found != nullptr &&
      info.dli_saddr == symbol) {
    const auto* entry = static_cast<const ElfW(Sym)*>(found);
    const unsigned type = entry->st_info & 0xfu;  // ELF32_ST_TYPE and ELF64_ST_TYPE alike
    if (type != STT_FUNC && type != STT_GNU_IFUNC) {
      return std::string("its ") + kModelPluginEntryPoint + " is not a function but " +
             (type == STT_OBJECT ? "data (" + bytes(entry->st_size) + ")"
                                 : "a symbol of ELF type " + format_number(type));
    }
  }
  if (!image.contains_code(symbol)) {
    return std::string("its ") + kModelPluginEntryPoint +
           " is not a function (it does not lie in the library's code)";
  }
  return {};
}

// The versions the plugin was built with against this build's; empty when they agree.
std::string version_mismatch(const EscapeModelPluginInfo& info) {
  if (info.api_version != kModelPluginApiVersion) {
    return "it was built for model-plugin API version " + format_number(info.api_version) +
           ", this escape speaks version " + format_number(kModelPluginApiVersion);
  }
  if (info.escape_version == nullptr || std::strcmp(info.escape_version, kVersion) != 0) {
    return "it was built against escape " + quoted(info.escape_version) + ", this is escape " +
           kVersion;
  }
  if (info.standard_library == nullptr ||
      std::strcmp(info.standard_library, kModelPluginStandardLibrary) != 0 ||
      info.model_entry_size != sizeof(ModelEntry)) {
    return "ABI mismatch: it was built with " + quoted(info.compiler) + " and " +
           quoted(info.standard_library) + " (ModelEntry of " +
           format_number(info.model_entry_size) + " bytes), this escape with " +
           kModelPluginCompiler + " and " + kModelPluginStandardLibrary + " (" +
           format_number(sizeof(ModelEntry)) + " bytes)";
  }
  return {};
}

// Why the fields of the plugin's info cannot be read; empty when they can. The strings are
// checked before version_mismatch compares them, `models` only once the API version is known
// to be this one (another version may lay the struct out differently).
std::string info_problem(const LoadedImage& image, const EscapeModelPluginInfo* info) {
  if (info == nullptr) return "its entry point gave nothing";
  if (!image.contains(info, sizeof(std::uint32_t), PF_R)) {
    return "its entry point gave an address outside the library";
  }
  if (info->api_version != kModelPluginApiVersion) return {};  // version_mismatch says it
  if (!image.contains(info, sizeof(*info), PF_R)) {
    return "its entry point gave an address outside the library";
  }
  for (const char* text : {info->escape_version, info->standard_library, info->compiler}) {
    if (text != nullptr && !image.contains_string(text)) {
      return "its entry point's version strings do not lie in the library";
    }
  }
  return {};
}

}  // namespace

std::string to_string(PluginFailure failure) {
  switch (failure) {
    case PluginFailure::kNotFound:
      return "not found";
    case PluginFailure::kNotLoadable:
      return "not loadable";
    case PluginFailure::kNotAModelLibrary:
      return "not a model library";
    case PluginFailure::kVersionMismatch:
      return "version mismatch";
    case PluginFailure::kBadModel:
      return "bad model";
    case PluginFailure::kDuplicateModel:
      return "duplicate model";
  }
  return "unknown";
}

LoadedPlugin load_model_plugin(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string prefix = "plugin '" + path + "': ";
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw PluginError(PluginFailure::kNotFound,
                      prefix + (fs::exists(path, error) ? "not a regular file" : "no such file"));
  }
  const std::string canonical = fs::canonical(path).string();

  static std::mutex mutex;
  static std::map<std::string, std::vector<std::string>> loaded;  // canonical path -> models
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = loaded.find(canonical); it != loaded.end()) {
    return {path, it->second, true};
  }

  const std::string not_loadable = "not a shared library that can be loaded: ";
  if (const std::string problem = elf_problem(canonical); !problem.empty()) {
    throw PluginError(PluginFailure::kNotLoadable, prefix + not_loadable + problem);
  }
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw PluginError(PluginFailure::kNotLoadable, prefix + not_loadable + quoted(dlerror()));
  }
  // A refused plugin is unloaded again; an accepted one stays for the life of the process
  // (its code backs the catalogue entries).
  const auto refuse = [&](PluginFailure failure, const std::string& reason) {
    dlclose(handle);
    return PluginError(failure, prefix + reason);
  };
  void* symbol = dlsym(handle, kModelPluginEntryPoint);
  if (symbol == nullptr) {
    throw refuse(PluginFailure::kNotAModelLibrary,
                 std::string("not an escape model library (it has no ") + kModelPluginEntryPoint +
                     " entry point; build it with the CMake function escape_add_model)");
  }
  // Nothing of the plugin is called or read before it is known to lie in the plugin.
  const LoadedImage image(handle);
  if (const std::string problem = entry_point_problem(image, symbol); !problem.empty()) {
    throw refuse(PluginFailure::kNotAModelLibrary, problem);
  }
  EntryPoint entry_point = nullptr;
  std::memcpy(&entry_point, &symbol, sizeof(entry_point));
  const EscapeModelPluginInfo* info = entry_point();
  if (const std::string problem = info_problem(image, info); !problem.empty()) {
    throw refuse(PluginFailure::kNotAModelLibrary, problem);
  }
  if (const std::string mismatch = version_mismatch(*info); !mismatch.empty()) {
    throw refuse(PluginFailure::kVersionMismatch, mismatch + "; rebuild it against this escape");
  }
  void* models_function = nullptr;
  std::memcpy(&models_function, &info->models, sizeof(models_function));
  if (models_function == nullptr) {
    throw refuse(PluginFailure::kNotAModelLibrary,
                 "its entry point gave no models function (null)");
  }
  if (!image.contains_code(models_function)) {
    throw refuse(PluginFailure::kNotAModelLibrary,
                 "its entry point's models function does not lie in the library's code");
  }

  std::size_t count = 0;
  const char* failure = nullptr;
  const void* models = info->models(&count, &failure);
  if (failure != nullptr) {
    throw refuse(PluginFailure::kBadModel, "its models cannot be built: " + quoted(failure));
  }
  if (models == nullptr || count == 0) {
    throw refuse(PluginFailure::kBadModel,
                 "it defines no models (is the ESCAPE_REGISTER_MODEL line missing?)");
  }
  std::vector<ModelEntry> entries;
  LoadedPlugin result{path, {}, false};
  for (std::size_t i = 0; i < count; ++i) {
    ModelEntry entry = static_cast<const ModelEntry*>(models)[i];
    entry.plugin = path;
    result.models.push_back(entry.name);
    entries.push_back(std::move(entry));
  }
  try {
    register_models(std::move(entries));
  } catch (const DuplicateModelError& e) {
    throw refuse(PluginFailure::kDuplicateModel, e.what());
  } catch (const std::invalid_argument& e) {
    throw refuse(PluginFailure::kBadModel, e.what());
  }
  loaded.emplace(canonical, result.models);
  return result;
}

}  // namespace escape
