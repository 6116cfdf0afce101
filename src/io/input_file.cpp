// input_file.cpp: regular files only, sizes checked before reading (taut/io/input_file.hpp).
#include "taut/io/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

#include "taut/errors.hpp"

namespace taut::io {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a fifo";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string special_file_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return "";
  return kind_of(st.st_mode);
}

InputFile::InputFile(const std::string& path) : path_(path) {
  // O_NONBLOCK: opening a fifo must not wait for a writer; it is refused just below.
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == EISDIR) throw InputError(path, 0, "is a directory, not a file");
    throw InputError(path, 0, "cannot open file");
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    ::close(fd_);
    throw InputError(path, 0, "cannot open file");
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "is a directory, not a file");
    throw InputError(path, 0, "is " + kind_of(st.st_mode) + ", not a regular file");
  }
  size_ = uint64_t(st.st_size);
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

void InputFile::check_size(uint64_t max, const std::string& what) const {
  if (size_ > max)
    throw InputError(path_, 0,
                     "file is " + std::to_string(size_) + " bytes, larger than the limit of " +
                         std::to_string(max) + " bytes for " + what);
}

void InputFile::read(uint64_t at, void* dst, size_t n) const {
  char* out = static_cast<char*>(dst);
  size_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd_, out + done, n - done, off_t(at + done));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0)
      throw InputError(path_, 0, std::string("error while reading file: ") + std::strerror(errno));
    if (r == 0)
      throw InputError(path_, 0,
                       "truncated at byte " + std::to_string(at + done) +
                           " (the file shrank while it was read)");
    done += size_t(r);
  }
}

std::string InputFile::read_prefix(size_t n) const {
  std::string out(size_t(std::min<uint64_t>(n, size_)), '\0');
  read(0, out.data(), out.size());
  return out;
}

std::string InputFile::read_all() const {
  std::string out;
  try {
    out.resize(size_t(size_));
  } catch (const std::bad_alloc&) {
    throw InputError(path_, 0,
                     "out of memory reading the file (" + std::to_string(size_) + " bytes)");
  } catch (const std::length_error&) {
    throw InputError(path_, 0,
                     "out of memory reading the file (" + std::to_string(size_) + " bytes)");
  }
  read(0, out.data(), out.size());
  return out;
}

std::string read_file_capped(const std::string& path, uint64_t max_bytes, const std::string& what) {
  const InputFile f(path);
  f.check_size(max_bytes, what);
  return f.read_all();
}

}  // namespace taut::io
