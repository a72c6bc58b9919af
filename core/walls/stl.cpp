// STL reading and writing: binary (80-byte header, uint32 count, 50 bytes a triangle) and ASCII
// ("solid ... facet normal ... outer loop, vertex x3, endloop, endfacet ... endsolid").
#include "core/walls/stl.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "core/range_error.hpp"

namespace soilcal::core {
namespace {

constexpr std::size_t kHeaderBytes = 84, kTriangleBytes = 50;

[[noreturn]] void bad(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}

std::string triangle_label(std::size_t k) { return "triangle " + std::to_string(k); }

std::string vec_text(const Vec3& v) {
  std::string s = "(";  // appended, not chained '+' (GCC 12's -Wrestrict false positive)
  s.append(format_number(v.x)).append(", ").append(format_number(v.y)).append(", ").append(format_number(v.z));
  return s.append(")");
}

// Finite vertices and a non-zero area (relative to the longest edge, so units do not matter).
void check_triangle(const Triangle& t, std::size_t k, const std::string& name) {
  const Vec3* v[3] = {&t.a, &t.b, &t.c};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]->x) || !std::isfinite(v[i]->y) || !std::isfinite(v[i]->z))
      bad(name, triangle_label(k) + ": vertex " + std::to_string(i) + " is not finite " + vec_text(*v[i]));
  const double l2 = std::max({norm_squared(t.b - t.a), norm_squared(t.c - t.b), norm_squared(t.a - t.c)});
  const double twice_area = norm(cross(t.b - t.a, t.c - t.a));
  if (!(twice_area > 1e-12 * l2))
    bad(name, triangle_label(k) + ": degenerate (zero area; vertices " + vec_text(t.a) + " " + vec_text(t.b) + " " +
                  vec_text(t.c) + ")");
}

Vec3 place(const Vec3& x, const StlPlacement& p) { return rotate(p.rotation, p.scale * x) + p.translation_m; }

float read_float(const char* b) {
  std::uint32_t u = 0;
  for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(b[i]);  // little-endian
  return std::bit_cast<float>(u);
}

std::uint32_t read_u32(const char* b) {
  std::uint32_t u = 0;
  for (int i = 3; i >= 0; --i) u = (u << 8) | static_cast<unsigned char>(b[i]);
  return u;
}

std::vector<Triangle> parse_binary(const std::string& bytes) {
  const std::uint32_t n = read_u32(bytes.data() + 80);
  std::vector<Triangle> tris(n);
  for (std::size_t k = 0; k < n; ++k) {
    const char* f = bytes.data() + kHeaderBytes + k * kTriangleBytes + 12;  // skip the stored normal
    Vec3* v[3] = {&tris[k].a, &tris[k].b, &tris[k].c};
    for (int i = 0; i < 3; ++i)
      *v[i] = {read_float(f + 12 * i), read_float(f + 12 * i + 4), read_float(f + 12 * i + 8)};
  }
  return tris;
}

// Whitespace tokens with their line numbers, for the ASCII grammar and its messages.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  bool next(std::string_view& token) {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ == text_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    token = text_.substr(start, pos_ - start);
    return true;
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] bool at_end() const { return pos_ == text_.size(); }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

class AsciiParser {
 public:
  AsciiParser(const std::string& bytes, const std::string& name) : tokens_(bytes), name_(name) {}

  std::vector<Triangle> parse() {
    std::string_view t;
    tokens_.next(t);  // "solid"; the rest of the line is the solid's name
    tokens_.skip_line();
    std::vector<Triangle> tris;
    while (true) {
      if (!tokens_.next(t)) bad(name_, "truncated after " + triangle_label(tris.size()) + ": no 'endsolid'");
      if (t == "endsolid") return tris;
      if (t != "facet") fail(tris.size(), "expected 'facet' or 'endsolid', found '" + std::string(t) + "'");
      tris.push_back(facet(tris.size()));
    }
  }

 private:
  Triangle facet(std::size_t k) {
    expect(k, "normal");
    for (int i = 0; i < 3; ++i) number(k, "the normal");  // ignored: the winding defines the normal
    expect(k, "outer");
    expect(k, "loop");
    Triangle tri;
    Vec3* v[3] = {&tri.a, &tri.b, &tri.c};
    for (int i = 0; i < 3; ++i) {
      expect(k, "vertex");
      const std::string what = "vertex " + std::to_string(i);
      *v[i] = {number(k, what), number(k, what), number(k, what)};
    }
    expect(k, "endloop");
    expect(k, "endfacet");
    return tri;
  }
  std::string_view word(std::size_t k) {
    std::string_view t;
    if (!tokens_.next(t)) bad(name_, triangle_label(k) + ": truncated (the file ends inside the facet)");
    return t;
  }
  void expect(std::size_t k, std::string_view keyword) {
    const std::string_view t = word(k);
    if (t != keyword) fail(k, "expected '" + std::string(keyword) + "', found '" + std::string(t) + "'");
  }
  double number(std::size_t k, const std::string& what) {
    const std::string_view t = word(k);
    double v = 0.0;
    const char* first = t.data();
    if (!t.empty() && t[0] == '+') ++first;  // from_chars refuses a leading '+'
    const auto [end, ec] = std::from_chars(first, t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size()) fail(k, what + ": '" + std::string(t) + "' is not a number");
    return v;
  }
  [[noreturn]] void fail(std::size_t k, const std::string& what) const {
    // a wrong last word with nothing after it is a file cut short
    if (tokens_.at_end()) bad(name_, triangle_label(k) + ": truncated (the file ends inside the facet)");
    bad(name_, triangle_label(k) + ": " + what + " (line " + std::to_string(tokens_.line()) + ")");
  }

  Tokens tokens_;
  const std::string& name_;
};

std::vector<Triangle> read_triangles(const std::string& bytes, const std::string& name) {
  const std::size_t size = bytes.size();
  if (size >= kHeaderBytes) {
    const std::uint64_t n = read_u32(bytes.data() + 80);
    const std::uint64_t need = kHeaderBytes + n * kTriangleBytes;
    if (size == need) return parse_binary(bytes);  // even if the header starts with "solid"
    if (bytes.compare(0, 5, "solid") != 0) {
      if (size < need)
        bad(name, "truncated: the header declares " + std::to_string(n) + " triangles (" + std::to_string(need) +
                      " bytes) but the file has " + std::to_string(size) + " bytes; " +
                      triangle_label((size - kHeaderBytes) / kTriangleBytes) + " is incomplete");
      bad(name, "bad header: it declares " + std::to_string(n) + " triangles (" + std::to_string(need) +
                    " bytes) but the file has " + std::to_string(size) + " bytes");
    }
  } else if (bytes.compare(0, 5, "solid") != 0) {
    bad(name, "bad header: " + std::to_string(size) +
                  " bytes, neither ASCII STL ('solid ...') nor a binary one (84-byte header)");
  }
  return AsciiParser(bytes, name).parse();
}

}  // namespace

std::vector<Triangle> parse_stl(const std::string& bytes, const std::string& name, const StlPlacement& placement) {
  if (!(placement.scale > 0.0) || !std::isfinite(placement.scale))
    throw_out_of_range(name + ": placement.scale", placement.scale,
                       {'(', 0, std::numeric_limits<double>::infinity(), ')'});
  std::vector<Triangle> tris = read_triangles(bytes, name);
  if (tris.empty()) bad(name, "no triangles");
  validate_triangles(tris, name);
  const StlPlacement p{placement.scale, normalized(placement.rotation), placement.translation_m};
  for (Triangle& t : tris) t = {place(t.a, p), place(t.b, p), place(t.c, p)};
  return tris;
}

void validate_triangles(const std::vector<Triangle>& triangles, const std::string& name) {
  for (std::size_t k = 0; k < triangles.size(); ++k) check_triangle(triangles[k], k, name);
}

std::vector<Triangle> load_stl(const std::string& path, const StlPlacement& placement) {
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "cannot open the file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_stl(bytes, path, placement);
}

Vec3 face_normal(const Triangle& t) {
  const Vec3 n = cross(t.b - t.a, t.c - t.a);
  const double l = norm(n);
  return l > 0.0 ? n * (1.0 / l) : Vec3{};
}

void write_stl_binary(const std::string& path, const std::vector<Triangle>& triangles) {
  std::ofstream out(path, std::ios::binary);
  if (!out) bad(path, "cannot write the file");
  std::string header(80, ' ');
  header.replace(0, 23, "binary STL from soilcal");
  out.write(header.data(), 80);
  auto put_u32 = [&](std::uint32_t u) {
    const char b[4] = {char(u & 0xff), char((u >> 8) & 0xff), char((u >> 16) & 0xff), char((u >> 24) & 0xff)};
    out.write(b, 4);
  };
  auto put_vec = [&](const Vec3& v) {
    for (double c : {v.x, v.y, v.z}) put_u32(std::bit_cast<std::uint32_t>(static_cast<float>(c)));
  };
  put_u32(static_cast<std::uint32_t>(triangles.size()));
  for (const Triangle& t : triangles) {
    put_vec(face_normal(t));
    put_vec(t.a);
    put_vec(t.b);
    put_vec(t.c);
    out.write("\0\0", 2);  // attribute byte count
  }
  if (!out) bad(path, "write failed");
}

void write_stl_ascii(const std::string& path, const std::vector<Triangle>& triangles, const std::string& solid_name) {
  std::ofstream out(path);
  if (!out) bad(path, "cannot write the file");
  char line[160];
  auto put = [&](const char* key, const Vec3& v) {
    std::snprintf(line, sizeof line, "%s %.9g %.9g %.9g\n", key, v.x, v.y, v.z);
    out << line;
  };
  out << "solid " << solid_name << "\n";
  for (const Triangle& t : triangles) {
    put("  facet normal", face_normal(t));
    out << "    outer loop\n";
    put("      vertex", t.a);
    put("      vertex", t.b);
    put("      vertex", t.c);
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid " << solid_name << "\n";
  if (!out) bad(path, "write failed");
}

}  // namespace soilcal::core
