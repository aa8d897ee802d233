// PLY (ASCII, binary little and big endian) in double precision, by the project: OpenMesh 9's
// reader passes coordinates through single precision, spins forever on a header without
// `end_header`, and loads truncated files with faces missing. Here every count of the header
// is checked against the bytes that follow it before anything is allocated, and a file that
// ends early, a NaN or a token that is not a number is an error naming the line (ASCII) or
// the element (binary).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "mesh_error.h"
#include "mesh_io_fields.h"
#include "mesh_io_formats.h"

namespace sspq {
namespace {

enum class Encoding { ascii, little_endian, big_endian };

struct ScalarType {
  int bytes = 0;  // 0: not a PLY type
  bool is_float = false, is_signed = false;
};

ScalarType scalar_type(std::string_view name) {
  if (name == "char" || name == "int8") return {1, false, true};
  if (name == "uchar" || name == "uint8") return {1, false, false};
  if (name == "short" || name == "int16") return {2, false, true};
  if (name == "ushort" || name == "uint16") return {2, false, false};
  if (name == "int" || name == "int32") return {4, false, true};
  if (name == "uint" || name == "uint32") return {4, false, false};
  if (name == "float" || name == "float32") return {4, true, true};
  if (name == "double" || name == "float64") return {8, true, true};
  return {};
}

struct Property {
  std::string name;
  ScalarType type;        // the value's type (the entries' type for a list)
  bool is_list = false;
  ScalarType count_type;  // lists: the type of the entry count
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  long header_line = 0;

  // The fewest bytes one element takes: binary, all scalars plus the list counts (empty
  // lists); ASCII, one character and a separator per value.
  std::uint64_t min_bytes(Encoding encoding) const {
    std::uint64_t bytes = 0;
    for (const Property& p : properties)
      bytes += encoding == Encoding::ascii ? 2 : (p.is_list ? p.count_type : p.type).bytes;
    return bytes;
  }
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after `end_header\n`
  long body_line = 0;    // line number of that byte
};

Header read_header(const std::string& path, const std::string& bytes) {
  // The header is text up to the line `end_header`; without one the file is refused before
  // any parsing of its body.
  std::size_t end = std::string::npos;
  for (std::size_t at = bytes.find("end_header"); at != std::string::npos;
       at = bytes.find("end_header", at + 1))
    if (at > 0 && bytes[at - 1] == '\n') {
      end = at;
      break;
    }
  if (bytes.compare(0, 3, "ply") != 0 || (bytes.size() > 3 && bytes[3] != '\n' && bytes[3] != '\r'))
    throw MeshIOError("cannot read '" + path + "': not a PLY file (it does not begin with 'ply')");
  if (end == std::string::npos)
    throw MeshIOError("cannot read '" + path + "': the PLY header has no 'end_header' line");
  Header header;
  const std::size_t newline = bytes.find('\n', end);
  header.body = newline == std::string::npos ? bytes.size() : newline + 1;

  TextFields text(path, std::string_view(bytes).substr(0, end));
  text.next_line(false);  // "ply"
  bool has_format = false;
  std::string_view keyword, field;
  while (text.next_line(false)) {
    text.next_field(keyword);
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      text.next_field(field);
      if (field == "ascii") header.encoding = Encoding::ascii;
      else if (field == "binary_little_endian") header.encoding = Encoding::little_endian;
      else if (field == "binary_big_endian") header.encoding = Encoding::big_endian;
      else throw MeshIOError(text.where() + "unknown PLY format '" + printable(field) + "'");
      has_format = true;
    } else if (keyword == "element") {
      Element element;
      if (!text.next_field(field)) throw MeshIOError(text.where() + "the element has no name");
      element.name = printable(field);
      const long long count = text.integer("the element count");
      if (count < 0)
        throw MeshIOError(text.where() + "the count of element '" + element.name +
                          "' is negative (" + std::to_string(count) + ")");
      element.count = static_cast<std::uint64_t>(count);
      element.header_line = text.line();
      header.elements.push_back(element);
    } else if (keyword == "property") {
      if (header.elements.empty())
        throw MeshIOError(text.where() + "a property before the first element");
      Property property;
      if (!text.next_field(field)) throw MeshIOError(text.where() + "the property has no type");
      if (field == "list") {
        property.is_list = true;
        std::string_view count_type, value_type;
        if (!text.next_field(count_type) || !text.next_field(value_type))
          throw MeshIOError(text.where() + "a list property needs a count type and a value type");
        property.count_type = scalar_type(count_type);
        property.type = scalar_type(value_type);
        if (!property.count_type.bytes || property.count_type.is_float || !property.type.bytes)
          throw MeshIOError(text.where() + "unknown list types '" + printable(count_type) +
                            " " + printable(value_type) + "'");
      } else {
        property.type = scalar_type(field);
        if (!property.type.bytes)
          throw MeshIOError(text.where() + "unknown property type '" + printable(field) + "'");
      }
      if (!text.next_field(field)) throw MeshIOError(text.where() + "the property has no name");
      property.name = std::string(field);
      header.elements.back().properties.push_back(property);
    } else {
      throw MeshIOError(text.where() + "unknown PLY header line '" + printable(keyword) + "'");
    }
  }
  if (!has_format) throw MeshIOError("'" + path + "': the PLY header has no 'format' line");
  header.body_line = 1 + static_cast<long>(std::count(bytes.begin(), bytes.begin() + header.body, '\n'));
  std::uint64_t left = bytes.size() - header.body + 1;
  for (const Element& e : header.elements) {
    const std::uint64_t each = e.min_bytes(header.encoding);
    if (each == 0 && e.count > 0)
      throw MeshIOError(at_line(path, e.header_line) + "element '" + e.name +
                        "' has no properties");
    if (!fits_in(e.count, each, left))
      throw MeshIOError(at_line(path, e.header_line) + "the header says " +
                        std::to_string(e.count) + " " + e.name + " elements, more than the " +
                        std::to_string(bytes.size() - header.body) +
                        " bytes after the header can hold");
    left -= e.count * each;
  }
  return header;
}

// Reads one value after another from the body; errors name the element being read.
class BodyReader {
 public:
  BodyReader(const std::string& path, const std::string& bytes, const Header& header)
      : path_(path),
        bytes_(bytes),
        encoding_(header.encoding),
        position_(header.body),
        text_(path, std::string_view(bytes).substr(header.body), header.body_line) {}

  void begin(const Element& element, std::uint64_t i) {
    element_ = &element;
    i_ = i;
  }

  double number(const ScalarType& type, const char* what) {
    if (encoding_ == Encoding::ascii) {
      std::string_view field;
      if (!text_.next_field_anywhere(field)) throw truncated();
      return type.is_float ? text_.to_coordinate(field, what)
                           : static_cast<double>(text_.to_integer(field, what));
    }
    if (bytes_.size() - position_ < static_cast<std::size_t>(type.bytes)) throw truncated();
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + position_, type.bytes);
    position_ += type.bytes;
    const bool swap = encoding_ == Encoding::big_endian;
    if (swap) std::reverse(raw, raw + type.bytes);
    double value;
    if (type.is_float) {
      if (type.bytes == 4) {
        float f;
        std::memcpy(&f, raw, 4);
        value = f;
      } else {
        std::memcpy(&value, raw, 8);
      }
      if (!std::isfinite(value)) throw bad("a NaN or infinite " + std::string(what));
      return value;
    }
    std::uint64_t u = 0;
    for (int b = type.bytes - 1; b >= 0; --b) u = (u << 8) | raw[b];
    if (type.is_signed && (raw[type.bytes - 1] & 0x80)) {
      const std::int64_t s = static_cast<std::int64_t>(u) - (std::int64_t{1} << (8 * type.bytes));
      return static_cast<double>(s);
    }
    return static_cast<double>(u);
  }

  // The entry count of a list, checked against the bytes left.
  std::uint64_t list_count(const Property& p) {
    const double count = number(p.count_type, "list count");
    if (count < 0) throw bad("a negative list count");
    const std::uint64_t n = static_cast<std::uint64_t>(count);
    const std::uint64_t each = encoding_ == Encoding::ascii ? 2 : p.type.bytes;
    if (!fits_in(n, each, left() + 1))
      throw bad("a list of " + std::to_string(n) +
                " entries, but the file ends before them (truncated?)");
    return n;
  }

  MeshIOError bad(const std::string& what) const {
    return MeshIOError(where() + element_->name + " " + std::to_string(i_) + " has " + what);
  }

 private:
  std::size_t left() const {
    return encoding_ == Encoding::ascii ? text_.bytes_left() : bytes_.size() - position_;
  }
  std::string where() const {
    return encoding_ == Encoding::ascii ? text_.where() : "'" + path_ + "': ";
  }
  MeshIOError truncated() const {
    return MeshIOError(where() + "the file ends in " + element_->name + " " +
                       std::to_string(i_) + " (truncated?)");
  }

  const std::string& path_;
  const std::string& bytes_;
  Encoding encoding_;
  std::size_t position_;
  TextFields text_;
  const Element* element_ = nullptr;
  std::uint64_t i_ = 0;
};

}  // namespace

PolygonMesh read_ply(const std::string& path) {
  const std::string bytes = read_file_bytes(path);
  const Header header = read_header(path, bytes);
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  for (const Element& e : header.elements) {
    if (e.name == "vertex") vertex = &e;
    if (e.name == "face") face = &e;
  }
  if (!vertex || !face) throw MeshIOError("'" + path + "': a PLY mesh needs vertex and face elements");
  if (vertex->count > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
      face->count > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw MeshIOError("'" + path + "': more vertices or faces than the helper can index");
  std::array<int, 3> xyz{-1, -1, -1};
  for (int k = 0; k < static_cast<int>(vertex->properties.size()); ++k)
    for (int c = 0; c < 3; ++c)
      if (vertex->properties[k].name == std::string(1, "xyz"[c]) && !vertex->properties[k].is_list)
        xyz[c] = k;
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    throw MeshIOError("'" + path + "': the vertex element needs scalar properties x, y and z");
  int corners_property = -1;
  for (int k = 0; k < static_cast<int>(face->properties.size()); ++k) {
    const Property& p = face->properties[k];
    if (p.is_list && !p.type.is_float && (p.name == "vertex_indices" || p.name == "vertex_index"))
      corners_property = k;
  }
  if (corners_property < 0)
    throw MeshIOError("'" + path + "': the face element needs an integer list 'vertex_indices'");

  PolygonMesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(vertex->count), 3);
  std::vector<double> corner_index;
  BodyReader body(path, bytes, header);
  for (const Element& e : header.elements)
    for (std::uint64_t i = 0; i < e.count; ++i) {
      body.begin(e, i);
      for (int k = 0; k < static_cast<int>(e.properties.size()); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          const double value = body.number(p.type, "coordinate");
          if (&e == vertex)
            for (int c = 0; c < 3; ++c)
              if (xyz[c] == k) mesh.V(static_cast<Eigen::Index>(i), c) = value;
          continue;
        }
        const std::uint64_t n = body.list_count(p);
        const bool corners = &e == face && k == corners_property;
        if (corners && n < 3) throw body.bad("fewer than three corners");
        for (std::uint64_t j = 0; j < n; ++j) {
          const double index = body.number(p.type, "index");
          if (!corners) continue;
          if (index < 0 || index >= static_cast<double>(vertex->count))
            throw InvalidMeshError(std::string(body.bad("a corner out of range").what()) +
                                   ": vertex " + std::to_string(static_cast<long long>(index)) +
                                   ", but the file has " + std::to_string(vertex->count) +
                                   " vertices");
          mesh.index.push_back(static_cast<int>(index));
        }
        if (corners) mesh.start.push_back(static_cast<int>(mesh.index.size()));
      }
    }
  return mesh;
}

}  // namespace sspq
