// Internal to mesh_io: a file's bytes, and the whitespace-separated fields of its text with
// numbers parsed strictly. Every error is a MeshIOError that names the file and the line.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace sspq {

// The whole file as bytes; MeshIOError if it cannot be opened or read.
std::string read_file_bytes(const std::string& path);

// A field of the file for an error message: at most 40 characters, bytes that are not
// printable ASCII as '?' (a message must stay valid text whatever the file holds).
std::string printable(std::string_view field);

// "'path' line N: ", the prefix of every error about one line.
std::string at_line(const std::string& path, long line);

// The text (a view into bytes kept by the caller) line by line, and the fields of the
// current line. Numbers are read with std::from_chars (independent of the C locale, which
// FreeCAD may have set to a decimal comma); a leading '+' is allowed.
class TextFields {
 public:
  // `first_line`: the line number of text[0] in the file (a PLY body starts after its header).
  TextFields(const std::string& path, std::string_view text, long first_line = 1);

  // Moves to the next line that has a field (and, with skip_comments, does not begin with
  // '#'); false at the end of the text.
  bool next_line(bool skip_comments);
  // The next field of the current line, or false at its end.
  bool next_field(std::string_view& field);
  // The next field anywhere from here on (crossing lines, as PLY's ASCII body does), or
  // false at the end of the text.
  bool next_field_anywhere(std::string_view& field);

  // The next field of the current line as a finite double / an integer; MeshIOError naming
  // the line and `what` if there is none or it is not one.
  double coordinate(const char* what);
  long long integer(const char* what);

  // The same conversions of a field already taken.
  double to_coordinate(std::string_view field, const char* what) const;
  long long to_integer(std::string_view field, const char* what) const;

  long line() const { return line_; }
  std::string where() const { return at_line(path_, line_); }
  // Bytes of the text after the current position.
  std::size_t bytes_left() const { return text_.size() - position_; }

 private:
  const std::string& path_;
  std::string_view text_;
  std::size_t position_ = 0;  // in text_: the start of the next field to look at
  std::size_t line_end_ = 0;  // the end of the current line
  long line_;
  bool started_ = false;
};

// Safe size arithmetic for header counts: count * bytes_each <= available, without overflow.
inline bool fits_in(std::uint64_t count, std::uint64_t bytes_each, std::uint64_t available) {
  return bytes_each == 0 ? true : count <= available / bytes_each;
}

}  // namespace sspq
