#include "itmnav/io/ply.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "itmnav/core/errors.h"
#include "itmnav/io/atomic_file.h"
#include "itmnav/io/text_parsing.h"

namespace itmnav::io {
namespace {

enum class Format { Ascii, BinaryLittle, BinaryBig };

struct ScalarType {
  std::string name;  // canonical PLY name
  int size = 0;
  bool is_float = false;
  bool is_signed = false;
};

bool scalarType(const std::string& name, ScalarType& out) {
  static const ScalarType types[] = {
      {"char", 1, false, true},    {"uchar", 1, false, false}, {"short", 2, false, true},
      {"ushort", 2, false, false}, {"int", 4, false, true},     {"uint", 4, false, false},
      {"float", 4, true, true},    {"double", 8, true, true}};
  static const std::pair<const char*, const char*> aliases[] = {
      {"int8", "char"},   {"uint8", "uchar"}, {"int16", "short"},   {"uint16", "ushort"},
      {"int32", "int"},   {"uint32", "uint"}, {"float32", "float"}, {"float64", "double"}};
  std::string canonical = name;
  for (const auto& [alias, real] : aliases) {
    if (name == alias) canonical = real;
  }
  for (const auto& t : types) {
    if (t.name == canonical) {
      out = t;
      return true;
    }
  }
  return false;
}

struct Property {
  std::string name;
  ScalarType type;
  bool is_list = false;
  ScalarType count_type;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Format format = Format::Ascii;
  std::string format_name;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  // byte offset of the first body byte
  std::int64_t body_line = 0;   // line number of the last header line
};

/// `file_size`: the whole file's size when `data` is only its beginning (0: data is the whole file).
Header parseHeader(const std::string& path, std::string_view data, std::vector<std::string>* comments = nullptr,
                   std::size_t file_size = 0) {
  LineReader lines(path, data);
  std::string_view line;
  if (!lines.next(line) || trim(line) != "ply") {
    throw ParseError(lines.location(), "magic", "a PLY file starting with 'ply'",
                     std::string(line.substr(0, 20)));
  }
  Header h;
  bool have_format = false;
  while (true) {
    if (!lines.next(line)) {
      throw ParseError(lines.location(), "header", "'end_header' before the end of the file", "");
    }
    const auto tok = splitWhitespace(line);
    if (!tok.empty() && tok[0] == "comment" && comments) {
      comments->emplace_back(trim(line.substr(line.find("comment") + 7)));
    }
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "format") {
      if (tok.size() < 2) throw ParseError(lines.location(), "format", "a format name", "");
      h.format_name = std::string(tok[1]);
      if (tok[1] == "ascii") h.format = Format::Ascii;
      else if (tok[1] == "binary_little_endian") h.format = Format::BinaryLittle;
      else if (tok[1] == "binary_big_endian") h.format = Format::BinaryBig;
      else
        throw ParseError(lines.location(), "format",
                         "ascii, binary_little_endian or binary_big_endian", std::string(tok[1]));
      have_format = true;
    } else if (tok[0] == "element") {
      if (tok.size() != 3) throw ParseError(lines.location(), "element", "'element NAME COUNT'", std::string(line));
      const auto count = parseInt(tok[2], lines.location(), "element count");
      if (count < 0) throw ParseError(lines.location(), "element count", "a non-negative integer", std::string(tok[2]));
      h.elements.push_back({std::string(tok[1]), static_cast<std::size_t>(count), {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) throw ParseError(lines.location(), "property", "an 'element' line before it", std::string(line));
      Property p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.is_list = true;
        if (!scalarType(std::string(tok[2]), p.count_type) || p.count_type.is_float)
          throw ParseError(lines.location(), "property list", "an integer count type", std::string(tok[2]));
        if (!scalarType(std::string(tok[3]), p.type))
          throw ParseError(lines.location(), "property list", "a PLY scalar type", std::string(tok[3]));
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        if (!scalarType(std::string(tok[1]), p.type))
          throw ParseError(lines.location(), "property", "a PLY scalar type", std::string(tok[1]));
        p.name = std::string(tok[2]);
      } else {
        throw ParseError(lines.location(), "property", "'property TYPE NAME' or 'property list T T NAME'", std::string(line));
      }
      h.elements.back().properties.push_back(p);
    } else if (tok[0] == "end_header") {
      break;
    } else {
      throw ParseError(lines.location(), "header", "a PLY header keyword", std::string(tok[0]));
    }
  }
  if (!have_format) throw ParseError(lines.location(), "format", "a 'format' line in the header", "");
  h.body_line = lines.lineNumber();
  h.body_offset = lines.offset();
  // Declared counts against what the body can hold, before anything is allocated or looped
  // over: a record takes at least its scalars' bytes (binary) or two characters per value
  // (ascii: the value and a separator), and an element without properties holds no record.
  // (+1 in ascii: the last record may lack its newline)
  const std::size_t total = file_size ? file_size : data.size();
  const std::size_t body = total - std::min(total, h.body_offset) + (h.format == Format::Ascii ? 1 : 0);
  std::size_t needed = 0;
  for (const Element& e : h.elements) {
    std::size_t per_record = 0;
    for (const Property& p : e.properties)
      per_record += h.format == Format::Ascii ? 2 : static_cast<std::size_t>(p.is_list ? p.count_type.size : p.type.size);
    if (e.count > 0 && per_record == 0) {
      throw ParseError({path, h.body_line, std::nullopt}, "element " + e.name, "properties for its " + std::to_string(e.count) + " records",
                       "none");
    }
    const std::size_t room = per_record ? (body - std::min(body, needed)) / per_record : 0;
    if (e.count > room) {
      throw ParseError({path, h.body_line, std::nullopt}, "element " + e.name,
                       "at most " + std::to_string(room) + " records (what the " + std::to_string(body) + " body bytes can hold)",
                       std::to_string(e.count) + " declared");
    }
    needed += e.count * per_record;
  }
  return h;
}

/// Reads scalars from the body, in ascii or binary form, with the location for errors.
class BodyReader {
 public:
  BodyReader(const std::string& path, std::string_view data, const Header& h)
      : path_(path), data_(data), format_(h.format), pos_(h.body_offset), line_(h.body_line) {}

  void beginRecord() {
    if (format_ != Format::Ascii) return;
    std::string_view line;
    do {
      if (pos_ >= data_.size()) {
        throw ParseError({path_, line_ + 1, std::nullopt}, "body", "more data lines", "end of file");
      }
      std::size_t end = data_.find('\n', pos_);
      if (end == std::string_view::npos) end = data_.size();
      line = data_.substr(pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      tokens_ = splitWhitespace(line);
    } while (tokens_.empty());
    token_ = 0;
  }

  void endRecord(const char* element) {
    if (format_ == Format::Ascii && token_ != tokens_.size()) {
      throw ParseError({path_, line_, std::nullopt}, element,
                       std::to_string(token_) + " values on the line",
                       std::to_string(tokens_.size()) + " values");
    }
  }

  double read(const ScalarType& t, const std::string& field) {
    if (format_ == Format::Ascii) {
      if (token_ >= tokens_.size()) {
        throw ParseError({path_, line_, std::nullopt}, field, "a value", "end of line");
      }
      return parseDouble(tokens_[token_++], {path_, line_, std::nullopt}, field);
    }
    if (pos_ + t.size > data_.size()) {
      throw ParseError({path_, std::nullopt, static_cast<std::int64_t>(pos_)}, field,
                       std::to_string(t.size) + " more bytes", "truncated file");
    }
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, t.size);
    const auto at = static_cast<std::int64_t>(pos_);
    pos_ += t.size;
    if (format_ == Format::BinaryBig) std::reverse(b, b + t.size);
    const double v = decode(b, t);
    // The same rule as the ascii body's: every value a finite number.
    if (!std::isfinite(v)) throw ParseError({path_, std::nullopt, at}, field, "a finite number", std::isnan(v) ? "nan" : "inf");
    return v;
  }

  std::size_t size() const { return data_.size(); }

  FileLocation location() const {
    if (format_ == Format::Ascii) return {path_, line_, std::nullopt};
    return {path_, std::nullopt, static_cast<std::int64_t>(pos_)};
  }

 private:
  static double decode(const unsigned char* b, const ScalarType& t) {
    switch (t.size) {
      case 1: return t.is_signed ? double(static_cast<std::int8_t>(b[0])) : double(b[0]);
      case 2: {
        std::uint16_t v;
        std::memcpy(&v, b, 2);
        return t.is_signed ? double(static_cast<std::int16_t>(v)) : double(v);
      }
      case 4: {
        if (t.is_float) {
          float f;
          std::memcpy(&f, b, 4);
          return f;
        }
        std::uint32_t v;
        std::memcpy(&v, b, 4);
        return t.is_signed ? double(static_cast<std::int32_t>(v)) : double(v);
      }
      default: {
        double d;
        std::memcpy(&d, b, 8);
        return d;
      }
    }
  }

  const std::string& path_;
  std::string_view data_;
  Format format_;
  std::size_t pos_;
  std::int64_t line_;
  std::vector<std::string_view> tokens_;
  std::size_t token_ = 0;
};

/// No surveyed site lies farther than this from its origin (UTM northings stay below 1e7 m): a
/// larger coordinate is no position, and would overflow the single-precision ray casting.
constexpr double kMaxCoordinate = 1e8;

std::string numberText(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

/// A list's length as read from the body: a whole number, and no longer than the file could
/// hold (each entry takes at least one byte), so that a length of 1e100 is refused at once.
std::size_t listLength(BodyReader& body, const Property& p) {
  const double n = body.read(p.count_type, p.name);
  if (!(n >= 0 && n == std::floor(n) && n <= static_cast<double>(body.size()))) {
    throw ParseError(body.location(), p.name, "a list length: a whole number no larger than the file", numberText(n));
  }
  return static_cast<std::size_t>(n);
}

bool isCoordinate(const std::string& name) { return name == "x" || name == "y" || name == "z"; }
bool isFaceIndexList(const Property& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

void readVertices(BodyReader& body, const Element& e, TriangleMesh& mesh) {
  int coord_index[3] = {-1, -1, -1};
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const auto& p = e.properties[i];
    if (isCoordinate(p.name)) coord_index[p.name[0] - 'x'] = static_cast<int>(i);
    else if (!p.is_list) mesh.vertex_attributes[p.name] = {p.type.name, {}};
  }
  for (int c = 0; c < 3; ++c) {
    if (coord_index[c] < 0) {
      throw ParseError(body.location(), std::string(1, char('x' + c)),
                       "a vertex property named '" + std::string(1, char('x' + c)) + "'", "");
    }
  }
  mesh.vertices.resize(e.count);
  for (auto& [name, attr] : mesh.vertex_attributes) attr.values.reserve(e.count);
  // Where each property's values go, found once (by name per value, the lookups were a third of
  // reading a million-point cloud): a coordinate (0-2), or an attribute's values.
  std::vector<int> coordinate(e.properties.size(), -1);
  std::vector<std::vector<double>*> values(e.properties.size(), nullptr);
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const auto& p = e.properties[i];
    if (isCoordinate(p.name)) coordinate[i] = p.name[0] - 'x';
    else if (!p.is_list) values[i] = &mesh.vertex_attributes[p.name].values;
  }
  for (std::size_t v = 0; v < e.count; ++v) {
    body.beginRecord();
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const auto& p = e.properties[i];
      if (p.is_list) {
        const std::size_t n = listLength(body, p);
        for (std::size_t k = 0; k < n; ++k) body.read(p.type, p.name);
        continue;
      }
      const double value = body.read(p.type, p.name);
      if (coordinate[i] < 0) {
        values[i]->push_back(value);
        continue;
      }
      if (std::abs(value) > kMaxCoordinate) {
        throw ParseError(body.location(), p.name, "a coordinate within +-1e8 m (vertex " + std::to_string(v) + ")",
                         std::to_string(value));
      }
      mesh.vertices[v][coordinate[i]] = value;
    }
    body.endRecord("vertex");
  }
}

void readFaces(BodyReader& body, const Element& e, TriangleMesh& mesh) {
  bool has_indices = false;
  for (const auto& p : e.properties) {
    if (isFaceIndexList(p)) has_indices = true;
    else if (!p.is_list) mesh.face_attributes[p.name] = {p.type.name, {}};
  }
  if (!has_indices && e.count > 0) {
    throw ParseError(body.location(), "face", "a 'property list ... vertex_indices'", "");
  }
  const double n_vertices = static_cast<double>(mesh.vertices.size());
  mesh.triangles.reserve(e.count);
  std::vector<int> polygon;
  for (std::size_t f = 0; f < e.count; ++f) {
    body.beginRecord();
    std::size_t fan_triangles = 1;
    std::vector<std::pair<std::string, double>> scalars;
    for (const auto& p : e.properties) {
      if (p.is_list) {
        const std::size_t n = listLength(body, p);
        std::vector<int>* target = isFaceIndexList(p) ? &polygon : nullptr;
        if (target) {
          if (n < 3) throw ParseError(body.location(), p.name, "at least 3 vertex indices", std::to_string(n));
          polygon.clear();
        }
        for (std::size_t k = 0; k < n; ++k) {
          const double idx = body.read(p.type, p.name);
          if (!target) continue;
          if (idx < 0 || idx >= n_vertices || idx != std::floor(idx)) {
            throw ParseError(body.location(), p.name,
                             "a vertex index in [0, " + std::to_string(mesh.vertices.size()) + ")",
                             numberText(idx));
          }
          polygon.push_back(static_cast<int>(idx));
        }
        if (target) {
          fan_triangles = polygon.size() - 2;
          for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
            mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
          }
        }
      } else {
        scalars.emplace_back(p.name, body.read(p.type, p.name));
      }
    }
    for (const auto& [name, value] : scalars) {
      auto& values = mesh.face_attributes[name].values;
      values.insert(values.end(), fan_triangles, value);
    }
    body.endRecord("face");
  }
}

void skipElement(BodyReader& body, const Element& e) {
  for (std::size_t r = 0; r < e.count; ++r) {
    body.beginRecord();
    for (const auto& p : e.properties) {
      const std::size_t n = p.is_list ? listLength(body, p) : 1;
      for (std::size_t k = 0; k < n; ++k) body.read(p.type, p.name);
    }
    body.endRecord(e.name.c_str());
  }
}

void checkColumns(const std::string& path, const std::map<std::string, Attribute>& attrs,
                  std::size_t count, const char* element) {
  for (const auto& [name, attr] : attrs) {
    ScalarType t;
    if (!scalarType(attr.type, t)) {
      throw InvalidArgument(path + ": " + element + " attribute '" + name + "' has unknown PLY type '" + attr.type + "'");
    }
    if (attr.values.size() != count) {
      throw InvalidArgument(path + ": " + element + " attribute '" + name + "' has " +
                            std::to_string(attr.values.size()) + " values, expected " + std::to_string(count));
    }
  }
}

template <class T>
void putBinaryAt(char*& p, T value) {
  std::memcpy(p, &value, sizeof(T));
  p += sizeof(T);
}

/// One scalar of a canonical type, little-endian, at `p` (which advances by its size).
void putScalarAt(char*& p, const std::string& type, double v) {
  if (type == "char") putBinaryAt(p, static_cast<std::int8_t>(v));
  else if (type == "uchar") putBinaryAt(p, static_cast<std::uint8_t>(v));
  else if (type == "short") putBinaryAt(p, static_cast<std::int16_t>(v));
  else if (type == "ushort") putBinaryAt(p, static_cast<std::uint16_t>(v));
  else if (type == "int") putBinaryAt(p, static_cast<std::int32_t>(v));
  else if (type == "uint") putBinaryAt(p, static_cast<std::uint32_t>(v));
  else if (type == "float") putBinaryAt(p, static_cast<float>(v));
  else putBinaryAt(p, v);
}

void putScalar(std::string& out, const std::string& type, double v, bool binary) {
  if (!binary) {
    std::ostringstream s;
    s.precision(type == "double" ? 17 : 9);
    s << v;
    out += s.str();
    return;
  }
  char b[8];
  char* p = b;
  putScalarAt(p, type, v);
  out.append(b, static_cast<std::size_t>(p - b));
}

std::string canonicalType(const std::string& type) {
  ScalarType t;
  scalarType(type, t);
  return t.name;
}

}  // namespace

TriangleMesh readPly(const std::string& path, std::vector<std::string>* comments) {
  const FileBytes file(path);  // mapped: a million-point scan is not copied first
  return plyFromBytes(file.view(), path, comments);
}

TriangleMesh plyFromBytes(std::string_view data, const std::string& path, std::vector<std::string>* comments) {
  const Header h = parseHeader(path, data, comments);
  BodyReader body(path, data, h);
  TriangleMesh mesh;
  bool have_vertices = false;
  for (const auto& e : h.elements) {
    if (e.name == "vertex") {
      readVertices(body, e, mesh);
      have_vertices = true;
    } else if (e.name == "face") {
      if (!have_vertices) throw ParseError(body.location(), "face", "the vertex element before faces", "");
      readFaces(body, e, mesh);
    } else {
      skipElement(body, e);
    }
  }
  if (!have_vertices) throw ParseError({path, h.body_line, std::nullopt}, "vertex", "an 'element vertex' in the header", "");
  return mesh;
}

PlyHeaderInfo readPlyHeader(const std::string& path) {
  requireReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot open file (missing or unreadable)");
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const Header h = parseHeader(path, head, nullptr, ec ? head.size() : static_cast<std::size_t>(size));
  PlyHeaderInfo info;
  info.format = h.format_name;
  for (const auto& e : h.elements) {
    if (e.name == "vertex") info.vertices = e.count;
    if (e.name == "face") info.faces = e.count;
  }
  return info;
}

void writePly(const std::string& path, const TriangleMesh& mesh, const PlyWriteOptions& options) {
  const std::string out = plyBytes(mesh, options, path);
  AtomicFile file(path);
  file.stream().write(out.data(), static_cast<std::streamsize>(out.size()));
  file.commit();
}

std::string plyBytes(const TriangleMesh& mesh, const PlyWriteOptions& options, const std::string& path) {
  checkColumns(path, mesh.vertex_attributes, mesh.vertices.size(), "vertex");
  checkColumns(path, mesh.face_attributes, mesh.triangles.size(), "face");
  const bool bin = options.binary;
  const std::string coord = options.double_coordinates ? "double" : "float";
  std::string out;
  out += "ply\nformat ";
  out += bin ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by itmnav " ITMNAV_VERSION "\n";
  for (const auto& c : options.comments) out += "comment " + c + "\n";
  out += "element vertex " + std::to_string(mesh.vertices.size()) + "\n";
  for (const char* c : {"x", "y", "z"}) out += "property " + coord + " " + c + "\n";
  for (const auto& [name, attr] : mesh.vertex_attributes) out += "property " + canonicalType(attr.type) + " " + name + "\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar int vertex_indices\n";
  for (const auto& [name, attr] : mesh.face_attributes) out += "property " + canonicalType(attr.type) + " " + name + "\n";
  out += "end_header\n";

  // Each column's canonical type and size, resolved once (per value it was most of the write's time).
  struct Column {
    std::string type;
    std::size_t bytes;
    bool is_float;
    const std::vector<double>* values;
  };
  auto columns = [](const std::map<std::string, Attribute>& attributes) {
    std::vector<Column> c;
    for (const auto& [name, attr] : attributes) {
      ScalarType t;
      scalarType(attr.type, t);
      c.push_back({t.name, static_cast<std::size_t>(t.size), t.name == "float", &attr.values});
    }
    return c;
  };
  const std::vector<Column> vertex_columns = columns(mesh.vertex_attributes), face_columns = columns(mesh.face_attributes);
  const auto checkTriangle = [&](std::size_t f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= mesh.vertices.size()) {
        throw InvalidArgument(path + ": triangle " + std::to_string(f) + " has vertex index " +
                              std::to_string(t[k]) + " outside [0, " + std::to_string(mesh.vertices.size()) + ")");
      }
    }
  };
  if (bin) {  // sized once, then filled through a pointer: no per-value append
    std::size_t per_vertex = options.double_coordinates ? 24 : 12, per_face = 13;
    for (const Column& c : vertex_columns) per_vertex += c.bytes;
    for (const Column& c : face_columns) per_face += c.bytes;
    const std::size_t head = out.size();
    out.resize(head + mesh.vertices.size() * per_vertex + mesh.triangles.size() * per_face);
    char* p = out.data() + head;
    auto put = [&p](const Column& column, std::size_t i) {
      if (column.is_float) putBinaryAt(p, static_cast<float>((*column.values)[i]));
      else putScalarAt(p, column.type, (*column.values)[i]);
    };
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      for (int c = 0; c < 3; ++c) {
        if (options.double_coordinates) putBinaryAt(p, mesh.vertices[v][c]);
        else putBinaryAt(p, static_cast<float>(mesh.vertices[v][c]));
      }
      for (const Column& column : vertex_columns) put(column, v);
    }
    for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
      checkTriangle(f);
      putBinaryAt(p, std::uint8_t{3});
      for (int k = 0; k < 3; ++k) putBinaryAt(p, static_cast<std::int32_t>(mesh.triangles[f][k]));
      for (const Column& column : face_columns) put(column, f);
    }
    return out;
  }
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (int c = 0; c < 3; ++c) {
      if (c) out += ' ';
      putScalar(out, coord, mesh.vertices[v][c], false);
    }
    for (const Column& column : vertex_columns) {
      out += ' ';
      putScalar(out, column.type, (*column.values)[v], false);
    }
    out += '\n';
  }
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    checkTriangle(f);
    const auto& t = mesh.triangles[f];
    out += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]);
    for (const Column& column : face_columns) {
      out += ' ';
      putScalar(out, column.type, (*column.values)[f], false);
    }
    out += '\n';
  }
  return out;
}

}  // namespace itmnav::io
