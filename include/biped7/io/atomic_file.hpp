#pragma once
/// \file atomic_file.hpp
/// Output files that are never left half-written (docs/conventions.md, CLI): the data is streamed to
/// a temporary file beside the target and renamed over it only when complete, so a failed or
/// interrupted run neither leaves a truncated file nor clobbers an existing one.

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace biped7 {

/// A file being written. Stream into `stream()`, then call commit(); if commit() is never
/// reached (an exception, an early return) the destructor deletes the temporary file and the
/// target stays as it was. The path "-" writes to standard output instead, directly, and so
/// does an existing target that is not a regular file (/dev/null, a named pipe): renaming a
/// file over it would replace the device or the pipe. Through a symbolic link the file it names
/// is replaced (or, for a dangling link, created), and the link stays. A replaced file keeps its
/// permissions.
class AtomicFile {
 public:
  /// Creates the temporary file next to `path`. Throws biped7::Error naming `parameter`
  /// (e.g. "--output") when the directory cannot be written.
  explicit AtomicFile(std::string path, std::string parameter = "--output");
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// The stream to write to (buffered).
  std::FILE* stream() const noexcept { return stream_; }
  /// Writes `text`.
  void write(const std::string& text);
  /// Flushes, syncs and renames the temporary file to the target. Throws biped7::Error on any
  /// write error (a full disk), in which case the target is untouched.
  void commit();

  /// The target path.
  const std::string& path() const noexcept { return path_; }
  /// The temporary path (empty for standard output, and for a target that exists and is not a
  /// regular file, such as /dev/null or a named pipe: that is written in place, since renaming
  /// over it would replace the device or pipe by a file).
  const std::string& temporary_path() const noexcept { return temporary_; }

  /// Installs SIGINT/SIGTERM/SIGHUP/SIGQUIT/SIGPIPE handlers that delete the temporary files of every open
  /// AtomicFile before the process dies, so that even an interrupted run leaves nothing behind,
  /// and ignores SIGXFSZ, so that a write past the file size limit is an error (EFBIG) that
  /// removes the temporary. Call once from main(); harmless to call twice.
  static void remove_temporaries_on_signal();

 private:
  std::string path_;
  std::string parameter_;
  std::string temporary_;
  std::string destination_;  // the file renamed onto: path_, or the file a symbolic link names
  std::FILE* stream_ = nullptr;
  bool committed_ = false;
  bool direct_ = false;  // the target is a device or a pipe: written in place, no temporary
};

/// Throws biped7::Error (naming `parameter`) when `output` is the same file as one of `inputs`
/// (pairs of an option name and a path; "-" and empty paths are skipped): writing it would
/// destroy what the run reads.
void refuse_output_onto_inputs(const std::string& output,
                               const std::vector<std::pair<std::string, std::string>>& inputs,
                               const std::string& parameter = "--output");

/// Writes `text` to `path` atomically ("-" for standard output).
void write_file_atomically(const std::string& path, const std::string& text,
                           const std::string& parameter = "--output");

}  // namespace biped7
