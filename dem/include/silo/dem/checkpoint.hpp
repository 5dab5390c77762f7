// Checkpoints: the complete mutable state of a run in one binary stream, so that a long run which
// is stopped (a time limit, Ctrl-C, a machine taken away) continues later to the bitwise same
// result as if it had never stopped.
//
// The stream is a magic word and a format version, then named sections of values and arrays.
// Values are written as their bytes, in the machine's byte order and layout: a checkpoint resumes
// with the build that wrote it, on the same kind of machine; it is not an exchange format (the
// particle snapshots are). Every section name and every array's element size is checked on
// reading, so a checkpoint of another system or another build fails with the name of the section
// where it diverged instead of running on with garbage.
//
// What a class saves is its mutable state only: its set-up (materials, shapes, wall meshes, the
// settings of a case deck) is rebuilt from the same input by the caller, and the class checks on
// loading that the set-up it finds matches the one that wrote the checkpoint.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace silo::dem {

/// A checkpoint cannot be read: truncated, of another format version, or written by a different
/// system. what() names the source and the section.
class CheckpointError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Types written as their bytes. Eigen's fixed-size vectors and the structs made of them are
/// plain arrays of doubles, but Eigen writes their copy constructors out, so they are not
/// "trivially copyable" in the language's sense: standard layout, trivially destructible and not
/// a pointer is the test that admits them and still rejects std::vector, std::string and pointers.
template <typename T>
inline constexpr bool is_checkpoint_bytes_v =
    std::is_standard_layout_v<T>&& std::is_trivially_destructible_v<T> && !std::is_pointer_v<T>;

class CheckpointWriter {
public:
  // 2: wall contacts stored compact; 3: pair loads stored in the reverse index's order; 4: contact
  // history per part; 5: the marker layer's result holds the classes' spreads; 6: the pairs' capillary
  // bridges; 7: the fill's list of shapes (a size distribution's classes)
  static constexpr std::uint32_t format_version = 7;

  /// Writes the magic word and the format version.
  explicit CheckpointWriter(std::ostream& out);

  /// Starts a named section (checked by CheckpointReader::section).
  void section(std::string_view name);

  template <typename T>
  void value(const T& v) {
    static_assert(is_checkpoint_bytes_v<T>, "not a plain value");
    bytes(&v, sizeof(T));
  }

  template <typename T>
  void array(const std::vector<T>& v) {
    static_assert(is_checkpoint_bytes_v<T>, "not an array of plain values");
    const std::uint64_t count = v.size();
    const std::uint32_t element = sizeof(T);
    bytes(&count, sizeof count);
    bytes(&element, sizeof element);
    if (count > 0) bytes(v.data(), count * sizeof(T));
  }

  void text(std::string_view s);

  /// Ends the stream (a last section that CheckpointReader::finish checks); throws
  /// CheckpointError when the stream failed.
  void finish();

private:
  void bytes(const void* data, std::size_t size);
  std::ostream& out_;
};

class CheckpointReader {
public:
  /// Reads and checks the magic word and the format version; `source` names the stream in
  /// errors (a file name).
  CheckpointReader(std::istream& in, std::string source);

  /// Reads the next section name; throws CheckpointError unless it is `name`.
  void section(std::string_view name);

  template <typename T>
  void value(T& v) {
    static_assert(is_checkpoint_bytes_v<T>, "not a plain value");
    bytes(&v, sizeof(T));
  }
  template <typename T>
  T value() {
    T v{};
    value(v);
    return v;
  }

  template <typename T>
  void array(std::vector<T>& v) {
    static_assert(is_checkpoint_bytes_v<T>, "not an array of plain values");
    std::uint64_t count = 0;
    std::uint32_t element = 0;
    bytes(&count, sizeof count);
    bytes(&element, sizeof element);
    if (element != sizeof(T)) fail("an array's element size differs from this build's");
    if (count > max_array_bytes / sizeof(T)) fail("an array is implausibly long");
    v.resize(count);
    if (count > 0) bytes(v.data(), count * sizeof(T));
  }

  std::string text();

  /// Throws CheckpointError with `what`, naming the source and the current section, unless
  /// `condition` (for the set-up checks of the classes that load themselves).
  void expect(bool condition, const std::string& what) const {
    if (!condition) fail(what);
  }
  [[noreturn]] void fail(const std::string& what) const;

  /// Checks the end mark that CheckpointWriter::finish wrote.
  void finish();

  const std::string& source() const { return source_; }

private:
  static constexpr std::uint64_t max_array_bytes = std::uint64_t(1) << 36;  // 64 GiB
  void bytes(void* data, std::size_t size);
  std::istream& in_;
  std::string source_;
  std::string section_ = "header";
};

}  // namespace silo::dem
