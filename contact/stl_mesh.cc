#include "contact/stl_mesh.h"

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "geometry/demand.h"
#include "io/atomic_file.h"
#include "io/input_error.h"

namespace finemotion::contact {
namespace {

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kCountBytes = 4;
constexpr std::size_t kFacetBytes = 50;  // normal, 3 vertices (12 floats), attribute (uint16)

[[noreturn]] void Fail(std::string_view source, int line, const std::string& reason) {
  throw io::InputError(io::InputLocation{std::string(source), line, ""}, reason);
}

void RequireScale(double scale) {
  if (!(std::isfinite(scale) && scale > 0)) {
    throw std::invalid_argument("STL: scale must be positive and finite, got " +
                                std::to_string(scale));
  }
}

// Collects facets and welds corners with identical coordinates into one vertex.
class Welder {
 public:
  explicit Welder(double scale) : scale_(scale) {}

  void AddFacet(const std::array<std::array<double, 3>, 3>& corners) {
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) tri[k] = Index(corners[k]);
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) return;  // no area
    mesh_.triangles.push_back(tri);
  }
  TriangleMesh Take() { return std::move(mesh_); }

 private:
  int Index(const std::array<double, 3>& p) {
    // + 0.0 turns -0 into +0, so both weld.
    const std::tuple<double, double, double> key{p[0] + 0.0, p[1] + 0.0, p[2] + 0.0};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) {
      mesh_.vertices.emplace_back(p[0] * scale_, p[1] * scale_, p[2] * scale_);
    }
    return it->second;
  }

  double scale_;
  std::map<std::tuple<double, double, double>, int> index_;
  TriangleMesh mesh_;
};

std::uint32_t ReadUint32(std::string_view bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int k = 3; k >= 0; --k) {
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(k)]);
  }
  return value;  // little-endian, as the format specifies, on any host
}

float ReadFloat(std::string_view bytes, std::size_t at) {
  return std::bit_cast<float>(ReadUint32(bytes, at));
}

void AppendUint32(std::string& out, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((value >> (8 * k)) & 0xff));
}

void AppendFloat(std::string& out, float value) {
  AppendUint32(out, std::bit_cast<std::uint32_t>(value));
}

TriangleMesh ParseBinary(std::string_view bytes, std::string_view source, double scale) {
  const std::uint32_t count = ReadUint32(bytes, kHeaderBytes);
  Welder welder(scale);
  for (std::uint32_t f = 0; f < count; ++f) {
    const std::size_t at = kHeaderBytes + kCountBytes + f * kFacetBytes + 12;  // skip normal
    std::array<std::array<double, 3>, 3> corners{};
    for (int v = 0; v < 3; ++v) {
      for (int c = 0; c < 3; ++c) {
        const float x = ReadFloat(bytes, at + static_cast<std::size_t>(12 * v + 4 * c));
        if (!std::isfinite(x)) {
          Fail(source, 0, "binary STL facet " + std::to_string(f) + " has a non-finite coordinate");
        }
        corners[v][c] = x;
      }
    }
    welder.AddFacet(corners);
  }
  return welder.Take();
}

// Whitespace-separated words with the line each starts on.
class Tokens {
 public:
  Tokens(std::string_view text, std::string_view source) : text_(text), source_(source) {}

  // The next word, or empty at the end of the text.
  std::string_view Next() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    last_line_ = line_;
    return text_.substr(start, pos_ - start);
  }
  // The rest of the current line (a solid's name), consumed.
  void SkipRestOfLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  void Expect(std::string_view word, std::string_view context) {
    const std::string_view got = Next();
    if (got != word) {
      Fail(source_, last_line_,
           "ASCII STL: expected '" + std::string(word) + "' " + std::string(context) + ", found " +
               Describe(got));
    }
  }
  double Number(std::string_view what) {
    std::string_view word = Next();
    const std::string_view original = word;
    if (!word.empty() && word.front() == '+') word.remove_prefix(1);  // from_chars rejects '+'
    double value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size() || word.empty()) {
      Fail(source_, last_line_,
           "ASCII STL: expected a number for " + std::string(what) + ", found " +
               Describe(original));
    }
    if (!std::isfinite(value)) {
      Fail(source_, last_line_,
           "ASCII STL: " + std::string(what) + " is not finite: " + std::string(original));
    }
    return value;
  }
  int line() const { return last_line_; }
  std::string Describe(std::string_view word) const {
    if (word.empty()) return "the end of the file (truncated?)";
    constexpr std::size_t kShown = 40;  // a binary file misread as ASCII shows garbage
    std::string shown(word.substr(0, kShown));
    if (word.size() > kShown) shown += "...";
    return "'" + shown + "'";
  }

 private:
  static bool IsSpace(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int last_line_ = 1;
};

TriangleMesh ParseAscii(std::string_view text, std::string_view source, double scale) {
  Tokens tokens(text, source);
  Welder welder(scale);
  int facets = 0;
  tokens.Expect("solid", "at the start");
  tokens.SkipRestOfLine();  // the solid's name, possibly empty or several words
  for (;;) {
    const std::string_view word = tokens.Next();
    if (word == "endsolid") {
      tokens.SkipRestOfLine();
      // Some exporters write several solids into one file; anything else is an error.
      const std::string_view after = tokens.Next();
      if (after.empty()) break;
      if (after != "solid") {
        Fail(source, tokens.line(),
             "ASCII STL: expected 'solid' or the end of the file after 'endsolid', found " +
                 tokens.Describe(after));
      }
      tokens.SkipRestOfLine();
      continue;
    }
    if (word != "facet") {
      Fail(source, tokens.line(),
           "ASCII STL: expected 'facet' or 'endsolid', found " + tokens.Describe(word));
    }
    tokens.Expect("normal", "after 'facet'");
    for (int c = 0; c < 3; ++c) tokens.Number("the facet normal");
    tokens.Expect("outer", "before a facet's vertices");
    tokens.Expect("loop", "after 'outer'");
    std::array<std::array<double, 3>, 3> corners{};
    for (int v = 0; v < 3; ++v) {
      tokens.Expect("vertex", "(a facet has exactly three)");
      for (int c = 0; c < 3; ++c) corners[v][c] = tokens.Number("a vertex coordinate");
    }
    tokens.Expect("endloop", "after a facet's three vertices");
    tokens.Expect("endfacet", "after 'endloop'");
    welder.AddFacet(corners);
    ++facets;
  }
  if (facets == 0) Fail(source, 0, "ASCII STL has no facets");
  return welder.Take();
}

}  // namespace

TriangleMesh ParseStl(std::string_view bytes, std::string_view source_name, double scale) {
  RequireScale(scale);
  const bool says_solid = bytes.substr(0, 5) == "solid";
  if (bytes.size() >= kHeaderBytes + kCountBytes) {
    const std::uint64_t count = ReadUint32(bytes, kHeaderBytes);
    const std::uint64_t expected = kHeaderBytes + kCountBytes + count * kFacetBytes;
    if (bytes.size() == expected) {
      if (count == 0) Fail(source_name, 0, "binary STL has no facets");
      return ParseBinary(bytes, source_name, scale);
    }
    if (!says_solid) {
      Fail(source_name, 0,
           std::string(bytes.size() < expected ? "truncated" : "overlong") +
               " binary STL: its header announces " + std::to_string(count) + " facets (" +
               std::to_string(expected) + " bytes) but the file has " +
               std::to_string(bytes.size()) + " bytes");
    }
  } else if (!says_solid) {
    Fail(source_name, 0,
         "not an STL file: " + std::to_string(bytes.size()) +
             " bytes, shorter than a binary STL header (84 bytes), and not starting with 'solid'");
  }
  return ParseAscii(bytes, source_name, scale);
}

TriangleMesh ReadStl(const std::filesystem::path& path, double scale) {
  RequireScale(scale);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path.string(), 0, "cannot open the file for reading");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) Fail(path.string(), 0, "read error");
  return ParseStl(bytes, path.string(), scale);
}

std::string ToBinaryStl(const TriangleMesh& mesh, double scale) {
  RequireScale(scale);
  FM_DEMAND(mesh.triangles.size() <= 0xffffffffu, "too many triangles for STL");
  std::string out;
  out.reserve(kHeaderBytes + kCountBytes + kFacetBytes * mesh.triangles.size());
  // The header must not start with "solid", or readers would try ASCII first.
  std::string header = "binary STL written by finemotion";
  header.resize(kHeaderBytes, ' ');
  out += header;
  AppendUint32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const auto& tri : mesh.triangles) {
    for (int i : tri) FM_DEMAND(i >= 0 && i < num_vertices, "triangle index out of range");
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d& b = mesh.vertices[tri[1]];
    const Eigen::Vector3d& c = mesh.vertices[tri[2]];
    Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() > 0) normal.normalize();
    for (int k = 0; k < 3; ++k) AppendFloat(out, static_cast<float>(normal[k]));
    for (int i : tri) {
      for (int k = 0; k < 3; ++k) {
        AppendFloat(out, static_cast<float>(mesh.vertices[i][k] / scale));
      }
    }
    out.push_back('\0');  // attribute byte count: 0
    out.push_back('\0');
  }
  return out;
}

void WriteBinaryStl(const TriangleMesh& mesh, const std::filesystem::path& path, double scale) {
  io::WriteFileAtomically(path, ToBinaryStl(mesh, scale));
}

}  // namespace finemotion::contact
