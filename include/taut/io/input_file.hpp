// taut/io/input_file.hpp: opening an input file safely: a regular file only (never a device, a
// fifo or a directory, which could block, never end or read as empty), its size checked against
// a cap for its kind before anything is read, and every read bounded by that size.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace taut::io {

/// Largest input file of each kind, checked before it is read (docs/errors.md, "Limits").
inline constexpr uint64_t kMaxScenarioFileBytes = uint64_t{64} << 20;  ///< 64 MiB
inline constexpr uint64_t kMaxAnswerFileBytes = uint64_t{64} << 20;    ///< 64 MiB
inline constexpr uint64_t kMaxYamlFileBytes = uint64_t{1} << 20;       ///< 1 MiB
inline constexpr uint64_t kMaxImageFileBytes = uint64_t{1} << 30;      ///< 1 GiB
/// Any other file read whole (the map cap is derived from the map's header, movingai.hpp).
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{1} << 30;  ///< 1 GiB

/// @brief An input file opened for reading: a regular file (symbolic links followed), its size
/// known. Throws InputError naming the file: "cannot open file", "is a directory, not a file",
/// "is a character device, not a regular file", ...
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  uint64_t size() const { return size_; }
  /// Throws InputError "file is N bytes, larger than the limit of M for WHAT" when size() > max.
  void check_size(uint64_t max, const std::string& what) const;
  /// Reads bytes [at, at + n) into dst; throws InputError when the file is shorter (it shrank).
  void read(uint64_t at, void* dst, size_t n) const;
  /// The first min(size(), n) bytes.
  std::string read_prefix(size_t n) const;
  /// The whole file; a failed allocation is an InputError "out of memory reading N bytes".
  std::string read_all() const;

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

/// @brief Reads a whole regular file of at most `max_bytes` bytes (`what` names the kind in the
/// message when it is larger). Throws InputError.
std::string read_file_capped(const std::string& path, uint64_t max_bytes, const std::string& what);

/// "a character device", "a fifo", ... for a file that exists and is not a regular file, or ""
/// (a regular file, or nothing there).
std::string special_file_kind(const std::string& path);

}  // namespace taut::io
