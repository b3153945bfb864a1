// Atomic output: mkstemp beside the target, stream, fsync, rename(2). rename within one
// directory is atomic on POSIX, so readers see either the old file or the whole new one. A
// target that exists and is not a regular file (a device, a named pipe) is written in place; a
// symbolic link to a file has the file replaced, not the link.
#include "biped7/io/atomic_file.hpp"

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include "biped7/core/error.hpp"

namespace biped7 {
namespace {

// Temporary paths of open AtomicFiles, for the signal handler: fixed storage, so that the
// handler touches no heap and calls only async-signal-safe functions (unlink, raise).
constexpr std::size_t max_open = 8;
constexpr std::size_t max_path = 4096;
std::array<std::array<char, max_path>, max_open> open_temporaries{};
std::array<std::atomic<bool>, max_open> slot_used{};

int register_temporary(const std::string& path) {
  if (path.size() + 1 > max_path) return -1;
  for (std::size_t i = 0; i < max_open; ++i) {
    bool expected = false;
    if (slot_used[i].compare_exchange_strong(expected, true)) {
      std::memcpy(open_temporaries[i].data(), path.c_str(), path.size() + 1);
      return static_cast<int>(i);
    }
  }
  return -1;
}

void unregister_temporary(const std::string& path) {
  for (std::size_t i = 0; i < max_open; ++i)
    if (slot_used[i].load() && path == open_temporaries[i].data()) {
      open_temporaries[i][0] = '\0';
      slot_used[i].store(false);
    }
}

// The signals on which the temporaries are removed before the process dies.
constexpr int removal_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};

extern "C" void remove_temporaries_and_die(int signal_number) {
  for (std::size_t i = 0; i < max_open; ++i)
    if (slot_used[i].load() && open_temporaries[i][0] != '\0') ::unlink(open_temporaries[i].data());
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string file_name_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The temporary's name beside `destination`: ".NAME.tmp.XXXXXX", with NAME cut so that the
// whole fits a file name (255 bytes on Linux file systems) when the target's own name is long.
std::string temporary_pattern(const std::string& destination) {
  constexpr std::size_t name_max = 255;
  const std::string suffix = ".tmp.XXXXXX";
  std::string name = file_name_of(destination);
  if (1 + name.size() + suffix.size() > name_max) name.resize(name_max - 1 - suffix.size());
  return directory_of(destination) + "/." + name + suffix;
}

// The file a symbolic link names, as a path (a relative target is relative to the link's
// directory); the link's own path when it is not a link.
std::string link_target(const std::string& path) {
  std::string target(4096, '\0');
  const ssize_t n = ::readlink(path.c_str(), target.data(), target.size());
  if (n <= 0 || static_cast<std::size_t>(n) >= target.size()) return path;
  target.resize(static_cast<std::size_t>(n));
  return target.front() == '/' ? target : directory_of(path) + "/" + target;
}

}  // namespace

AtomicFile::AtomicFile(std::string path, std::string parameter)
    : path_(std::move(path)), parameter_(std::move(parameter)) {
  if (path_ == "-") {
    stream_ = stdout;
    return;
  }
  if (path_.empty() || path_.back() == '/')
    throw Error(parameter_, path_, parameter_ + " = '" + path_ + "' must name a file");
  struct stat target {};
  const bool exists = ::stat(path_.c_str(), &target) == 0;
  if (exists && S_ISDIR(target.st_mode))
    throw Error(parameter_, path_, parameter_ + " = " + path_ + " is a directory, must name a file");
  if (exists && !S_ISREG(target.st_mode)) {
    // A device, a named pipe or a socket (/dev/null, a FIFO a script reads): written in place.
    // Renaming a temporary over it would replace the device by a regular file (as root, even
    // /dev/null), and there is no old content to keep.
    stream_ = std::fopen(path_.c_str(), "wb");
    if (!stream_) throw Error(parameter_, path_, parameter_ + " = " + path_ + ": " + std::strerror(errno));
    direct_ = true;
    return;
  }
  // Through a symbolic link to a file: the temporary goes beside the file it names and replaces
  // that file, so that the link stays a link. A dangling link is followed too: the file it
  // names is created.
  destination_ = path_;
  struct stat link {};
  if (::lstat(path_.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    if (!exists) {
      destination_ = link_target(path_);
    } else if (char* resolved = ::realpath(path_.c_str(), nullptr)) {
      destination_ = resolved;
      std::free(resolved);
    }
  }
  std::string pattern = temporary_pattern(destination_);
  // The signals that remove temporaries wait while the file is created and registered: one in
  // between would leave it behind.
  sigset_t removing, previous;
  sigemptyset(&removing);
  for (int s : removal_signals) sigaddset(&removing, s);
  pthread_sigmask(SIG_BLOCK, &removing, &previous);
  const int fd = ::mkstemp(pattern.data());
  const int create_error = errno;
  if (fd >= 0) register_temporary(pattern);
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (fd < 0)
    throw Error(parameter_, path_,
                parameter_ + " = " + path_ + ": cannot write in directory " + directory_of(destination_) +
                    ": " + std::strerror(create_error));
  temporary_ = pattern;
  // The permissions of the file replaced (0600 stays 0600), or those an ordinary new file would
  // get (mkstemp makes it 0600).
  if (exists) {
    ::fchmod(fd, static_cast<mode_t>(target.st_mode & 07777));
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, static_cast<mode_t>(0666 & ~mask));
  }
  stream_ = ::fdopen(fd, "wb");
  if (!stream_) {
    ::close(fd);
    ::unlink(temporary_.c_str());
    unregister_temporary(temporary_);
    throw Error(parameter_, path_, parameter_ + " = " + path_ + ": " + std::strerror(errno));
  }
  std::setvbuf(stream_, nullptr, _IOFBF, 1 << 16);
}

AtomicFile::~AtomicFile() {
  if (stream_ == stdout) {
    std::fflush(stdout);
    return;
  }
  if (!committed_) {
    if (stream_) std::fclose(stream_);
    if (!direct_) {
      ::unlink(temporary_.c_str());
      unregister_temporary(temporary_);
    }
  }
}

void AtomicFile::write(const std::string& text) {
  if (std::fwrite(text.data(), 1, text.size(), stream_) != text.size())
    throw Error(parameter_, path_, parameter_ + " = " + path_ + ": write failed: " + std::strerror(errno));
}

void AtomicFile::commit() {
  if (committed_) return;
  if (stream_ == stdout) {
    // An earlier fwrite may have failed with nothing left to flush: the error flag tells.
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      const int error = errno;
      throw Error(parameter_, path_,
                  parameter_ + " = -: write to standard output failed" +
                      (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
    }
    committed_ = true;
    return;
  }
  // A device or a pipe written in place has nothing to sync (fsync fails on /dev/null) and
  // nothing to rename.
  const bool flushed = std::fflush(stream_) == 0 && (direct_ || ::fsync(::fileno(stream_)) == 0) &&
                       !std::ferror(stream_);
  const int saved = errno;
  const bool closed = std::fclose(stream_) == 0;
  stream_ = nullptr;
  if (!flushed || !closed) {
    if (!direct_) {
      ::unlink(temporary_.c_str());
      unregister_temporary(temporary_);
    }
    throw Error(parameter_, path_,
                parameter_ + " = " + path_ + ": write failed: " + std::strerror(flushed ? errno : saved));
  }
  if (direct_) {
    committed_ = true;
    return;
  }
  if (std::rename(temporary_.c_str(), destination_.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temporary_.c_str());
    unregister_temporary(temporary_);
    throw Error(parameter_, path_,
                parameter_ + " = " + path_ + ": cannot replace the file: " + std::strerror(rename_error));
  }
  unregister_temporary(temporary_);
  committed_ = true;
}

void AtomicFile::remove_temporaries_on_signal() {
  for (int s : removal_signals) std::signal(s, remove_temporaries_and_die);
  // A write past the file size limit (ulimit -f) fails with EFBIG instead of killing the
  // process with SIGXFSZ, so that the failing write's error path removes the temporary.
  std::signal(SIGXFSZ, SIG_IGN);
}

void refuse_output_onto_inputs(const std::string& output,
                               const std::vector<std::pair<std::string, std::string>>& inputs,
                               const std::string& parameter) {
  struct stat out {};
  if (output == "-" || output.empty() || ::stat(output.c_str(), &out) != 0 || !S_ISREG(out.st_mode)) return;
  for (const auto& [name, path] : inputs) {
    struct stat in {};
    if (path.empty() || path == "-" || ::stat(path.c_str(), &in) != 0) continue;
    if (in.st_dev == out.st_dev && in.st_ino == out.st_ino)
      throw Error(parameter, output,
                  parameter + " = " + output + " is the " + name + " file: writing it would destroy the input; "
                  "choose another output file");
  }
}

void write_file_atomically(const std::string& path, const std::string& text,
                           const std::string& parameter) {
  AtomicFile file(path, parameter);
  file.write(text);
  file.commit();
}

}  // namespace biped7
