#include "mesh_io_fields.h"

#include <charconv>
#include <cmath>
#include <fstream>

#include "mesh_error.h"

namespace sspq {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

}  // namespace

std::string printable(std::string_view field) {
  std::string out(field.substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return field.size() > 40 ? out + "..." : out;
}

std::string read_file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshIOError("cannot open '" + path + "' for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw MeshIOError("cannot read '" + path + "': cannot tell its size");
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (!in.read(bytes.data(), size)) throw MeshIOError("cannot read '" + path + "': read error");
  return bytes;
}

std::string at_line(const std::string& path, long line) {
  return "'" + path + "' line " + std::to_string(line) + ": ";
}

TextFields::TextFields(const std::string& path, std::string_view text, long first_line)
    : path_(path), text_(text), line_(first_line - 1) {}

bool TextFields::next_line(bool skip_comments) {
  if (started_) position_ = line_end_ < text_.size() ? line_end_ + 1 : text_.size();
  started_ = true;
  while (position_ < text_.size()) {
    ++line_;
    const std::size_t newline = text_.find('\n', position_);
    line_end_ = newline == std::string_view::npos ? text_.size() : newline;
    std::size_t first = position_;
    while (first < line_end_ && is_space(text_[first])) ++first;
    if (first < line_end_ && !(skip_comments && text_[first] == '#')) {
      position_ = first;
      return true;
    }
    position_ = line_end_ < text_.size() ? line_end_ + 1 : text_.size();
  }
  line_end_ = text_.size();
  return false;
}

bool TextFields::next_field(std::string_view& field) {
  while (position_ < line_end_ && is_space(text_[position_])) ++position_;
  if (position_ >= line_end_) return false;
  std::size_t end = position_;
  while (end < line_end_ && !is_space(text_[end])) ++end;
  field = text_.substr(position_, end - position_);
  position_ = end;
  return true;
}

bool TextFields::next_field_anywhere(std::string_view& field) {
  if (started_ && next_field(field)) return true;
  return next_line(false) && next_field(field);
}

double TextFields::coordinate(const char* what) {
  std::string_view field;
  if (!next_field(field)) throw MeshIOError(where() + what + " is missing");
  return to_coordinate(field, what);
}

long long TextFields::integer(const char* what) {
  std::string_view field;
  if (!next_field(field)) throw MeshIOError(where() + what + " is missing");
  return to_integer(field, what);
}

double TextFields::to_coordinate(std::string_view field, const char* what) const {
  std::string_view digits = field;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range)
    throw MeshIOError(where() + what + " '" + printable(field) +
                      "' is outside the range of double precision");
  if (error != std::errc() || end != digits.data() + digits.size())
    throw MeshIOError(where() + what + " '" + printable(field) + "' is not a number");
  if (!std::isfinite(value))
    throw MeshIOError(where() + what + " '" + printable(field) + "' is not a finite number");
  return value;
}

long long TextFields::to_integer(std::string_view field, const char* what) const {
  std::string_view digits = field;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range)
    throw MeshIOError(where() + what + " '" + printable(field) + "' is out of range");
  if (error != std::errc() || end != digits.data() + digits.size())
    throw MeshIOError(where() + what + " '" + printable(field) + "' is not an integer");
  return value;
}

}  // namespace sspq
