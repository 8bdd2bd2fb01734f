#include "escape/core/atomic_file.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>

namespace escape {
namespace {

namespace fs = std::filesystem;

// The temporary files open now, as C strings the signal handler can unlink (unlink is
// async-signal-safe; nothing else is touched there).
constexpr int kSlots = 256;
std::array<std::atomic<char*>, kSlots> g_partial{};
std::mutex g_install_mutex;
bool g_installed = false;

extern "C" void remove_partial_files_and_reraise(int signal_number) {
  for (auto& slot : g_partial) {
    if (char* path = slot.load()) unlink(path);
  }
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

void install_interrupt_cleanup() {
  std::lock_guard<std::mutex> lock(g_install_mutex);
  if (g_installed) return;
  for (const int signal_number : {SIGINT, SIGTERM}) {
    struct sigaction action {};
    action.sa_handler = remove_partial_files_and_reraise;
    sigemptyset(&action.sa_mask);
    sigaction(signal_number, &action, nullptr);
  }
  g_installed = true;
}

int register_partial(const std::string& path) {
  char* copy = new char[path.size() + 1];
  std::memcpy(copy, path.c_str(), path.size() + 1);
  for (int i = 0; i < kSlots; ++i) {
    char* expected = nullptr;
    if (g_partial[i].compare_exchange_strong(expected, copy)) return i;
  }
  delete[] copy;
  return -1;  // table full: the file is still atomic, only not removed on Ctrl-C
}

void release(int slot) {
  if (slot < 0) return;
  delete[] g_partial[slot].exchange(nullptr);
}

[[noreturn]] void fail(const fs::path& path, const std::string& reason) {
  throw std::runtime_error("cannot write " + path.string() + ": " + reason);
}

// errno's text, or `otherwise` when errno says nothing (0).
std::string reason_of(int error, const char* otherwise) {
  return error != 0 ? std::string(std::strerror(error)) : std::string(otherwise);
}

// The file a chain of symbolic links ends at (which need not exist: a dangling link names
// the file to create).
fs::path follow_symbolic_links(const fs::path& path) {
  fs::path p = path;
  for (int depth = 0; depth < 40; ++depth) {
    std::error_code error;
    if (!fs::is_symlink(fs::symlink_status(p, error)) || error) return p;
    const fs::path link = fs::read_symlink(p, error);
    if (error) fail(path, "cannot read the symbolic link " + p.string() + ": " + error.message());
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  fail(path, std::strerror(ELOOP));
}

// The process's file-creation mask, read without changing it (Linux reports it in
// /proc/self/status; elsewhere the common 022).
mode_t process_umask() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Umask:", 0) == 0) {
      return static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
    }
  }
  return 022;
}

std::string octal(mode_t mode) {
  std::array<char, 8> text{};
  std::snprintf(text.data(), text.size(), "%04o", static_cast<unsigned>(mode & 07777));
  return text.data();
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path)
    : path_(std::move(path)), exceptions_at_start_(std::uncaught_exceptions()) {
  target_ = follow_symbolic_links(path_);
  struct stat status {};
  const bool exists = ::stat(target_.c_str(), &status) == 0;
  mode_t mode = 0666 & ~process_umask();
  if (exists) {
    if (S_ISDIR(status.st_mode)) fail(path_, "it is a directory");
    if (S_ISREG(status.st_mode)) {
      if ((status.st_mode & 0222) == 0) {
        fail(path_, "it is read-only (mode " + octal(status.st_mode) + ")");
      }
      if (::access(target_.c_str(), W_OK) != 0) fail(path_, reason_of(errno, "not writable"));
      mode = status.st_mode & 07777;
    } else {
      in_place_ = true;  // a device, FIFO or socket: replacing the node would destroy it
    }
  }
  if (in_place_) {
    partial_ = target_;
  } else {
    install_interrupt_cleanup();
    std::string name = target_.string() + ".XXXXXX.partial";
    const int fd = ::mkstemps(name.data(), 8);
    if (fd < 0) {
      fail(path_, "cannot create a file in its folder: " + reason_of(errno, "mkstemp failed"));
    }
    partial_ = name;
    slot_ = register_partial(name);
    // mkstemp makes the file 0600: give it the permissions of the file it replaces, or
    // those a new file gets; the owner too where the process may set it.
    ::fchmod(fd, mode);
    if (exists && ::fchown(fd, status.st_uid, status.st_gid) != 0) {
      // Not the owner's to give (not root): the new file is the writer's, as with cp.
    }
    ::close(fd);
  }
  errno = 0;
  stream_.open(partial_, std::ios::out | std::ios::trunc);
  if (!stream_) {
    const int error = errno;
    discard();
    fail(path_, reason_of(error, "it cannot be opened for writing"));
  }
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      target_(std::move(other.target_)),
      partial_(std::move(other.partial_)),
      stream_(std::move(other.stream_)),
      in_place_(other.in_place_),
      slot_(other.slot_),
      exceptions_at_start_(other.exceptions_at_start_) {
  other.slot_ = -1;
  other.partial_.clear();
}

AtomicFile::~AtomicFile() {
  if (slot_ == -1 && !stream_.is_open()) return;
  if (std::uncaught_exceptions() > exceptions_at_start_) {
    discard();
    return;
  }
  try {
    commit();
  } catch (...) {
    discard();  // a destructor must not throw; the output stays absent
  }
}

void AtomicFile::commit() {
  if (!stream_.is_open()) return;
  // A write that failed before (a large one goes straight to the file) left its errno.
  bool failed = stream_.fail();
  int error = failed ? errno : 0;
  if (!failed) {
    errno = 0;
    stream_.flush();
    failed = stream_.fail();
    error = failed ? errno : 0;
  }
  errno = 0;
  stream_.close();
  if (!failed && stream_.fail()) {
    failed = true;
    error = errno;
  }
  if (!failed && !in_place_ && ::rename(partial_.c_str(), target_.c_str()) != 0) {
    failed = true;
    error = errno;
  }
  if (failed) {
    discard();
    fail(path_, reason_of(error, "a write failed"));
  }
  release(slot_);
  slot_ = -1;
}

void AtomicFile::discard() noexcept {
  if (stream_.is_open()) stream_.close();
  if (!in_place_ && !partial_.empty()) ::unlink(partial_.c_str());
  release(slot_);
  slot_ = -1;
}

}  // namespace escape
