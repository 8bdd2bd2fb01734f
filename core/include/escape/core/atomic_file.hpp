#pragma once
// AtomicFile: an output file that is either complete or absent, never truncated (the
// studies' CSV and meta.json files, `escape --output FILE`).
//
// What is at the path decides how it is written:
//   - nothing, or a regular file: the data go to a temporary file of a unique name beside it
//     (`<name>.XXXXXX.partial`, made by mkstemp, so concurrent writers never share one), and
//     commit() renames it onto the path in one step; a reader never sees half a file. A file
//     that is replaced keeps its permission bits (and, where allowed, its owner);
//   - a symbolic link (also a dangling one): the same for the file it points to; the link
//     stays;
//   - a device, FIFO or socket (`/dev/null`, `/dev/stdout`, a named pipe): written in place,
//     since replacing the node would destroy it;
//   - a directory, a read-only file, or a folder that does not exist: refused when the
//     AtomicFile is made, before any work is done.
// Errors name the path and the system's reason (errno's text).
//
// When the writer is left by an exception the temporary file is removed and the path is
// untouched. Ctrl-C (SIGINT) or SIGTERM while files are open removes their temporary files,
// then ends the process as the signal would have: the outputs written so far stay complete,
// the ones being written stay absent.
//
//   AtomicFile file("out/study/cases.csv");
//   file.stream() << "x,y\n";
//   file.commit();  // out/study/cases.csv appears, complete

#include <filesystem>
#include <fstream>

namespace escape {

class AtomicFile {
 public:
  // Opens the temporary file (or the device in place) for writing; throws
  // std::runtime_error naming the path and the reason when it cannot.
  explicit AtomicFile(std::filesystem::path path);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Commits, unless an exception thrown since construction is unwinding (then discards).
  ~AtomicFile();

  std::ofstream& stream() { return stream_; }
  // The path as given.
  const std::filesystem::path& path() const { return path_; }
  // Where the data go while being written: the temporary file, or the target itself when
  // it is written in place.
  const std::filesystem::path& partial_path() const { return partial_; }
  // True for a device, FIFO or socket, which is written directly.
  bool in_place() const { return in_place_; }

  // Flushes, closes and (for a temporary file) renames it onto the target; throws
  // std::runtime_error naming the path and the reason if a write, the close or the rename
  // failed (the temporary file is then removed). Does nothing the second time.
  void commit();
  // Closes and removes the temporary file; the path is left as it was.
  void discard() noexcept;

 private:
  std::filesystem::path path_;     // as given
  std::filesystem::path target_;   // after following symbolic links
  std::filesystem::path partial_;  // the temporary file, or target_ when in place
  std::ofstream stream_;
  bool in_place_ = false;
  int slot_ = -1;  // in the interrupt cleanup's table, -1 when done
  int exceptions_at_start_ = 0;
};

}  // namespace escape
