#pragma once
// The one way rigmap writes a file: the content goes to a temporary file with a unique name in the
// same directory (".<stem>.tmp-<random><extension>", created exclusively, so two processes writing
// the same output never share a temporary; the extension is kept for writers that choose a format
// by it) and is renamed over the destination only once it is complete and flushed. Any other
// outcome (an exception in the writer, a failed stream, a destructor reached without commit())
// removes the temporary file. An existing destination is left untouched until the rename, and a
// reader never sees a partial file: the last writer to commit wins with a whole file.

#include <fstream>
#include <functional>
#include <string>

namespace rigmap {

class AtomicFile {
 public:
  // How the content is written: through stream(), or by another library (OpenImageIO, FFmpeg)
  // that opens temporary_path() itself.
  enum class Writer { kStream, kExternal };

  // Creates the temporary file. Throws InputError naming `path` when the destination is wrong
  // (empty, its directory does not exist, or it names a directory), and StageError (exit 3) when
  // the directory refuses the file (read-only, no permission, full), with the system's reason.
  explicit AtomicFile(std::string path, Writer writer = Writer::kStream);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::string& path() const { return path_; }
  const std::string& temporary_path() const { return temp_; }

  // Flushes and closes the stream (kStream) and renames the temporary file to path(). Throws
  // StageError (and removes the temporary) when the stream failed or the rename fails.
  void commit();

 private:
  std::string path_;
  std::string temp_;
  std::ofstream out_;
  Writer writer_;
  bool committed_ = false;
  int live_slot_ = -1;  // where remove_temporaries_on_termination() finds temp_ (-1: not there)
};

// Makes SIGTERM, SIGINT and SIGHUP (a farm cancelling a task, Ctrl-C, a closed terminal) remove
// the temporary file of every AtomicFile not yet committed, then end the process as the signal
// would have. Files already under their final names are whole and stay. Call it once, early in
// main(); a signal whose handler is not the default one is left alone. (SIGKILL cannot be caught:
// it can leave a temporary, never a partial file under a final name.)
void remove_temporaries_on_termination();

// Runs `write` on the stream of an AtomicFile for `path` and commits. If `write` throws, the
// exception propagates and no file (temporary or final) is left.
void write_file_atomically(const std::string& path,
                           const std::function<void(std::ostream&)>& write);

// The one way rigmap replaces a folder (a blessed reference, a folder of frames): `fill` writes
// the new content into a fresh folder beside `target` (a unique hidden name, created exclusively),
// which then takes target's name in one step: an exchange (renameat2 RENAME_EXCHANGE) where the
// file system has one, else the old folder steps aside for a moment. The old folder is removed
// afterwards. If `fill` throws, the fresh folder is removed, the exception propagates and
// `target` is untouched; a failed rename is a StageError naming target. A reader sees the old
// folder or the new one, never a mixture.
void replace_folder_atomically(const std::string& target,
                               const std::function<void(const std::string& fresh)>& fill);

}  // namespace rigmap
