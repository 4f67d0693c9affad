#pragma once
// Writing a file so that a failed run leaves nothing behind: the content goes to a temporary file
// in the same directory (so the final rename stays on one file system and is atomic on POSIX) and
// is renamed over the destination only once it is complete and flushed. Any other outcome (an
// exception in the writer, a failed stream, a destructor reached without commit()) removes the
// temporary file. An existing destination is left untouched until the rename.

#include <fstream>
#include <functional>
#include <string>

namespace retarget {

class AtomicFile {
 public:
  // Opens "<dir>/.<name>.tmp-<random>" for writing (binary). Throws InputError naming `path` when
  // the destination is wrong (its directory does not exist, or `path` names a directory), and
  // std::runtime_error (a failed write, exit 3) when the directory refuses the file (read-only,
  // no permission, full), with the system's reason.
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return temp_; }

  // Flushes, closes and renames the temporary file to path(). Throws std::runtime_error (and
  // removes the temporary) when the stream failed or the rename fails.
  void commit();

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Convenience: runs `write` on the stream of an AtomicFile for `path` and commits. If `write`
// throws, the exception propagates and no file (temporary or final) is left.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

}  // namespace retarget
