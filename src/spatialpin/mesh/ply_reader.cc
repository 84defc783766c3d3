#include "spatialpin/mesh/ply_reader.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

enum class Scalar { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct ScalarType {
  std::string_view name, alias;
  Scalar scalar;
  size_t size;
  double lo, hi;  // range of the integer types, checked on ascii values
  bool integer() const { return scalar != Scalar::kFloat32 && scalar != Scalar::kFloat64; }
};

constexpr double kInf = HUGE_VAL;
constexpr std::array<ScalarType, 8> kScalarTypes = {{
    {"char", "int8", Scalar::kInt8, 1, INT8_MIN, INT8_MAX},
    {"uchar", "uint8", Scalar::kUint8, 1, 0, UINT8_MAX},
    {"short", "int16", Scalar::kInt16, 2, INT16_MIN, INT16_MAX},
    {"ushort", "uint16", Scalar::kUint16, 2, 0, UINT16_MAX},
    {"int", "int32", Scalar::kInt32, 4, INT32_MIN, INT32_MAX},
    {"uint", "uint32", Scalar::kUint32, 4, 0, UINT32_MAX},
    {"float", "float32", Scalar::kFloat32, 4, -kInf, kInf},
    {"double", "float64", Scalar::kFloat64, 8, -kInf, kInf},
}};

enum class Encoding { kAscii, kLittleEndian, kBigEndian };

struct Property {
  std::string name;
  const ScalarType* type = nullptr;        // of the value, or of the list items
  const ScalarType* count_type = nullptr;  // set for a list property
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  size_t body_offset = 0;
};

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (true) {
    i = line.find_first_not_of(" \t", i);
    if (i == std::string_view::npos) return out;
    const size_t end = std::min(line.find_first_of(" \t", i), line.size());
    out.push_back(line.substr(i, end - i));
    i = end;
  }
}

Header ParseHeader(std::string_view bytes, const std::string& what) {
  size_t pos = 0;
  int line_number = 0;
  // The next line without its '\n' or "\r\n"; `pos` moves past the '\n', so
  // after end_header it is the first byte of the body.
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= bytes.size()) return std::nullopt;
    const size_t end = std::min(bytes.find('\n', pos), bytes.size());
    std::string_view line = bytes.substr(pos, end - pos);
    pos = std::min(end + 1, bytes.size());
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    return line;
  };
  auto bad = [&](std::string_view problem, std::string_view line) {
    return Error(fmt::format("{}: PLY header line {}: {} in '{}'", what, line_number, problem, line));
  };
  auto scalar_type = [&](std::string_view name, std::string_view line) {
    for (const ScalarType& t : kScalarTypes)
      if (name == t.name || name == t.alias) return &t;
    throw bad(fmt::format("unknown type '{}'", name), line);
  };

  const auto magic = next_line();
  if (!magic || Tokens(*magic) != std::vector<std::string_view>{"ply"})
    throw Error(fmt::format("{}: not a PLY file (the first line is not 'ply')", what));

  Header header;
  bool have_format = false;
  while (const auto line = next_line()) {
    const std::vector<std::string_view> t = Tokens(*line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (t.size() != 3 || t[2] != "1.0") throw bad("expected 'format <encoding> 1.0'", *line);
      if (t[1] == "ascii") header.encoding = Encoding::kAscii;
      else if (t[1] == "binary_little_endian") header.encoding = Encoding::kLittleEndian;
      else if (t[1] == "binary_big_endian") header.encoding = Encoding::kBigEndian;
      else throw bad(fmt::format("unknown format '{}'", t[1]), *line);
      have_format = true;
    } else if (t[0] == "element") {
      Element e;
      if (t.size() != 3 ||
          std::from_chars(t[2].data(), t[2].data() + t[2].size(), e.count).ptr != t[2].data() + t[2].size())
        throw bad("expected 'element <name> <count>'", *line);
      e.name = t[1];
      header.elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (header.elements.empty()) throw bad("property before any element", *line);
      Property p;
      if (t.size() == 5 && t[1] == "list") {
        p.count_type = scalar_type(t[2], *line);
        if (!p.count_type->integer()) throw bad("list count type is not an integer type", *line);
        p.type = scalar_type(t[3], *line);
        p.name = t[4];
      } else if (t.size() == 3) {
        p.type = scalar_type(t[1], *line);
        p.name = t[2];
      } else {
        throw bad("expected 'property <type> <name>' or 'property list <type> <type> <name>'", *line);
      }
      header.elements.back().properties.push_back(std::move(p));
    } else if (t[0] == "end_header") {
      if (!have_format) throw Error(fmt::format("{}: PLY header has no format line", what));
      header.body_offset = pos;
      return header;
    } else {
      throw bad("unknown keyword", *line);
    }
  }
  throw Error(fmt::format("{}: PLY header has no end_header line (not a PLY file or truncated?)", what));
}

template <typename T>
double FromRaw(const unsigned char* raw) {
  T value;
  std::memcpy(&value, raw, sizeof value);
  return static_cast<double>(value);
}

// Values of the body one by one, ascii or binary, with the element and record
// being read kept for the error messages.
class BodyReader {
 public:
  BodyReader(std::string_view body, Encoding encoding, const std::string& what)
      : body_(body),
        ascii_(encoding == Encoding::kAscii),
        swap_((encoding == Encoding::kBigEndian) != (std::endian::native == std::endian::big)),
        what_(what) {}

  void SetPlace(const Element& element, uint64_t record) {
    element_ = &element;
    record_ = record;
  }

  double Read(const ScalarType& type) { return ascii_ ? ReadAscii(type) : ReadBinary(type); }

 private:
  Error Truncated() const {
    return Error(fmt::format("{}: PLY body ends early (truncated file?) in element '{}' record {} of {}", what_,
                             element_->name, record_, element_->count));
  }

  double ReadBinary(const ScalarType& type) {
    if (body_.size() - pos_ < type.size) throw Truncated();
    std::array<unsigned char, 8> raw{};
    std::memcpy(raw.data(), body_.data() + pos_, type.size);
    pos_ += type.size;
    if (swap_) std::reverse(raw.begin(), raw.begin() + type.size);
    switch (type.scalar) {
      case Scalar::kInt8: return FromRaw<int8_t>(raw.data());
      case Scalar::kUint8: return FromRaw<uint8_t>(raw.data());
      case Scalar::kInt16: return FromRaw<int16_t>(raw.data());
      case Scalar::kUint16: return FromRaw<uint16_t>(raw.data());
      case Scalar::kInt32: return FromRaw<int32_t>(raw.data());
      case Scalar::kUint32: return FromRaw<uint32_t>(raw.data());
      case Scalar::kFloat32: return FromRaw<float>(raw.data());
      case Scalar::kFloat64: return FromRaw<double>(raw.data());
    }
    return 0;  // unreachable: the switch covers every Scalar
  }

  double ReadAscii(const ScalarType& type) {
    pos_ = std::min(body_.find_first_not_of(" \t\r\n\f\v", pos_), body_.size());
    if (pos_ == body_.size()) throw Truncated();
    const size_t end = std::min(body_.find_first_of(" \t\r\n\f\v", pos_), body_.size());
    const std::string_view token = body_.substr(pos_, end - pos_);
    pos_ = end;
    const std::string_view digits = token.starts_with('+') ? token.substr(1) : token;  // from_chars rejects '+'
    double value = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    const bool parsed = ec == std::errc() && ptr == digits.data() + digits.size();
    if (!parsed || (type.integer() && (value != std::floor(value) || value < type.lo || value > type.hi)))
      throw Error(fmt::format("{}: PLY value '{}' is not a valid {} in element '{}' record {}", what_, token,
                              type.name, element_->name, record_));
    return value;
  }

  std::string_view body_;
  size_t pos_ = 0;
  bool ascii_, swap_;
  const std::string& what_;
  const Element* element_ = nullptr;
  uint64_t record_ = 0;
};

// Out-of-range doubles become infinities for the finiteness check downstream
// (a plain cast would be undefined behaviour).
float ToFloat(double v) { return std::abs(v) <= FLT_MAX ? static_cast<float>(v) : static_cast<float>(std::copysign(kInf, v)); }

// What a property of the vertex or face element is read for.
enum Role { kSkip, kX, kY, kZ, kRed, kGreen, kBlue, kCorners, kNumRoles };

std::vector<Role> Roles(const Element& e) {
  std::vector<Role> roles;
  for (const Property& p : e.properties) {
    Role r = kSkip;
    if (e.name == "vertex" && p.count_type == nullptr) {
      constexpr std::array<std::pair<std::string_view, Role>, 6> kVertexRoles = {
          {{"x", kX}, {"y", kY}, {"z", kZ}, {"red", kRed}, {"green", kGreen}, {"blue", kBlue}}};
      for (const auto& [name, role] : kVertexRoles)
        if (p.name == name) r = role;
    } else if (e.name == "face" && p.count_type != nullptr &&
               (p.name == "vertex_indices" || p.name == "vertex_index")) {
      r = kCorners;
    }
    roles.push_back(r);
  }
  return roles;
}

const Element* FindElement(const Header& h, std::string_view name, const std::string& what) {
  const Element* found = nullptr;
  for (const Element& e : h.elements)
    if (e.name == name) {
      if (found != nullptr) throw Error(fmt::format("{}: PLY header has more than one '{}' element", what, name));
      found = &e;
    }
  return found;
}

}  // namespace

TriangleMesh ParsePly(std::string_view bytes, const std::string& what) {
  const Header header = ParseHeader(bytes, what);
  const Element* vertex = FindElement(header, "vertex", what);
  if (vertex == nullptr) throw Error(fmt::format("{}: PLY header has no vertex element", what));
  if (vertex->count > static_cast<uint64_t>(INT_MAX))
    throw Error(fmt::format("{}: PLY has {} vertices, more than a mesh can index", what, vertex->count));
  const std::vector<Role> vertex_roles = Roles(*vertex);
  for (const Role r : {kX, kY, kZ})
    if (std::find(vertex_roles.begin(), vertex_roles.end(), r) == vertex_roles.end())
      throw Error(fmt::format("{}: PLY vertex element has no property {}", what, "xyz"[r - kX]));
  const Element* face = FindElement(header, "face", what);
  if (face != nullptr) {
    const std::vector<Role> roles = Roles(*face);
    if (std::find(roles.begin(), roles.end(), kCorners) == roles.end())
      throw Error(fmt::format("{}: PLY face element has no list property vertex_indices", what));
  }

  // Integer colours are 0-255, float colours 0-1.
  std::array<double, 3> color_divisor{};
  bool has_colors = true;
  for (const Role r : {kRed, kGreen, kBlue}) {
    const auto it = std::find(vertex_roles.begin(), vertex_roles.end(), r);
    if (it == vertex_roles.end()) has_colors = false;
    else color_divisor[r - kRed] = vertex->properties[it - vertex_roles.begin()].type->integer() ? 255.0 : 1.0;
  }

  const std::string_view body = bytes.substr(header.body_offset);
  BodyReader reader(body, header.encoding, what);
  TriangleMesh mesh;
  // No more records than the body has bytes for: a lying header cannot make us
  // reserve gigabytes.
  mesh.vertices.reserve(std::min<uint64_t>(vertex->count, body.size() / 3));
  if (has_colors) mesh.vertex_colors.reserve(mesh.vertices.capacity());
  if (face != nullptr) mesh.faces.reserve(std::min<uint64_t>(face->count, body.size() / 4));

  std::array<double, kNumRoles> values{};
  std::vector<int> corners;
  for (const Element& e : header.elements) {
    // Records of no property hold no bytes: there is nothing to read, and
    // counting a declared 10^13 of them one by one hangs (found by fuzz/ply).
    if (e.properties.empty()) continue;
    const std::vector<Role> roles = Roles(e);
    for (uint64_t i = 0; i < e.count; ++i) {
      reader.SetPlace(e, i);
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        if (prop.count_type == nullptr) {
          values[roles[p]] = reader.Read(*prop.type);
          continue;
        }
        const double n = reader.Read(*prop.count_type);
        if (n < 0)
          throw Error(fmt::format("{}: PLY list '{}' has negative length {} in element '{}' record {}", what,
                                  prop.name, n, e.name, i));
        corners.clear();
        for (uint64_t k = 0; k < static_cast<uint64_t>(n); ++k) {
          const double v = reader.Read(*prop.type);
          if (roles[p] != kCorners) continue;
          if (v != std::floor(v) || v < 0 || v >= static_cast<double>(vertex->count))
            throw Error(fmt::format("{}: PLY face {} has vertex index {} outside 0..{}", what, i, v,
                                    static_cast<int64_t>(vertex->count) - 1));
          corners.push_back(static_cast<int>(v));
        }
        if (roles[p] == kCorners)  // a fan; fewer than three corners give no triangle
          for (size_t k = 2; k < corners.size(); ++k) mesh.faces.emplace_back(corners[0], corners[k - 1], corners[k]);
      }
      if (&e != vertex) continue;
      mesh.vertices.emplace_back(ToFloat(values[kX]), ToFloat(values[kY]), ToFloat(values[kZ]));
      if (has_colors) {
        Eigen::Vector3f c;
        for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(std::clamp(values[kRed + k] / color_divisor[k], 0.0, 1.0));
        mesh.vertex_colors.push_back(c);
      }
    }
  }
  return mesh;
}

TriangleMesh ReadPly(const std::filesystem::path& path) { return ParsePly(ReadFileBytes(path), path.string()); }

}  // namespace spatialpin
