#pragma once
//! @file mesh_io.hpp
//! Triangle-mesh loading for obstacle models: binary STL, ASCII STL and Wavefront OBJ.
//! Eigen and the standard library only (no FCL), so it can be used and tested on its own.
//!
//! Every function reports failure through its return value: an empty string on success, else
//! a one-line message that starts with `mesh file '<name>': ` and says what is wrong (cannot
//! open, empty, malformed at line N, no triangles, non-finite coordinate, bad index...).
//! No exception leaves these functions; arbitrary bytes never crash them. On failure the output
//! mesh is left empty.
//!
//! Formats:
//! - STL: ASCII (`solid` ... `facet normal` / `outer loop` / 3 x `vertex` / `endloop` /
//!   `endfacet` ... `endsolid`, several solids allowed) or binary (80-byte header, uint32
//!   little-endian triangle count, 50 bytes per triangle; the file size must be exactly
//!   84 + 50 n). A file that starts with `solid` but does not parse as ASCII is tried as binary,
//!   since some exporters write `solid` into the binary header. Normals are ignored.
//! - OBJ: `v x y z [w]` (extra columns such as vertex colours are ignored) and `f` with
//!   `i`, `i/t`, `i//n` or `i/t/n` references, 1-based or negative (relative). Polygons are
//!   split into a triangle fan. Texture, normal, grouping and material statements are ignored;
//!   any other statement is an error, so that garbage is not mistaken for an empty mesh.
//! Coordinates are kept in the file's units; the caller scales them.

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <Eigen/Core>

#include "sbmpo/spacecraft/constraints/obstacles/triangle_mesh.hpp"

namespace sbmpo::spacecraft {

namespace detail::mesh_io {

inline std::string prefix(const std::string& name) { return "mesh file '" + name + "': "; }

inline bool is_space(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

inline std::string printable(std::string_view token) {
  std::string out;
  for (char c : token.substr(0, 32)) {
    const auto u = static_cast<unsigned char>(c);
    out += (u >= 0x20 && u < 0x7f) ? c : '?';
  }
  if (token.size() > 32) out += "...";
  return out;
}

inline bool parse_double(std::string_view token, double& out) noexcept {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+', which files do contain
  const auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last && std::isfinite(out);
}

inline bool parse_long(std::string_view token, long long& out) noexcept {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;
  const auto res = std::from_chars(first, last, out);
  return res.ec == std::errc() && res.ptr == last;
}

inline bool iequals(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

//! Whitespace tokenizer over a text buffer that tracks the line number.
class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}

  //! Next token, or an empty view at the end of the text.
  std::string_view next() noexcept {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  //! Skip to the start of the next line (used for free-text names).
  void skip_line() noexcept {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  std::size_t line() const noexcept { return line_; }

 private:
  void skip_space() noexcept {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

inline std::string parse_stl_ascii(std::string_view text, const std::string& name,
                                   TriangleMesh& mesh) {
  Tokenizer tok(text);
  const auto fail = [&](const std::string& what) {
    return prefix(name) + "malformed ASCII STL at line " + std::to_string(tok.line()) + ": " + what;
  };
  const auto expect = [&](std::string_view want, std::string& err) {
    const std::string_view t = tok.next();
    if (iequals(t, want)) return true;
    err = fail("expected '" + std::string(want) + "', found '" +
               (t.empty() ? std::string("end of file") : printable(t)) + "'");
    return false;
  };
  const auto read3 = [&](Eigen::Vector3d& p, std::string& err) {
    for (int k = 0; k < 3; ++k) {
      const std::string_view t = tok.next();
      if (!parse_double(t, p[k])) {
        err = fail("expected a finite number, found '" +
                   (t.empty() ? std::string("end of file") : printable(t)) + "'");
        return false;
      }
    }
    return true;
  };

  std::string err;
  if (!expect("solid", err)) return err;
  tok.skip_line();  // the solid's name is free text
  for (;;) {
    const std::string_view t = tok.next();
    if (t.empty()) break;  // tolerate a missing final 'endsolid'
    if (iequals(t, "endsolid")) {
      tok.skip_line();
      const std::string_view more = tok.next();
      if (more.empty()) break;
      if (!iequals(more, "solid")) return fail("expected 'solid' or end of file after 'endsolid'");
      tok.skip_line();
      continue;
    }
    if (!iequals(t, "facet")) {
      return fail("expected 'facet' or 'endsolid', found '" + printable(t) + "'");
    }
    Eigen::Vector3d normal;
    if (!expect("normal", err) || !read3(normal, err)) return err;
    if (!expect("outer", err) || !expect("loop", err)) return err;
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d p;
      if (!expect("vertex", err) || !read3(p, err)) return err;
      mesh.vertices.push_back(p);
    }
    if (!expect("endloop", err) || !expect("endfacet", err)) return err;
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  if (mesh.triangles.empty()) return prefix(name) + "ASCII STL contains no triangles";
  return {};
}

inline std::uint32_t read_le32(const unsigned char* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

inline float read_le_float(const unsigned char* p) noexcept {
  const std::uint32_t bits = read_le32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

inline std::string parse_stl_binary(std::string_view bytes, const std::string& name,
                                    TriangleMesh& mesh) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t n = read_le32(data + 80);
  if (n == 0) return prefix(name) + "binary STL contains no triangles";
  mesh.vertices.reserve(3u * static_cast<std::size_t>(n));
  mesh.triangles.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const unsigned char* rec = data + 84 + 50 * static_cast<std::size_t>(i) + 12;  // skip normal
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d p;
      for (int j = 0; j < 3; ++j) p[j] = static_cast<double>(read_le_float(rec + 12 * k + 4 * j));
      if (!p.allFinite()) {
        return prefix(name) + "malformed binary STL: triangle " + std::to_string(i) +
               " has a non-finite coordinate";
      }
      mesh.vertices.push_back(p);
    }
    mesh.triangles.push_back({base, base + 1, base + 2});
  }
  return {};
}

//! One face reference `i`, `i/t`, `i//n` or `i/t/n`: returns the 0-based vertex index or -1.
inline long long obj_vertex_ref(std::string_view token, std::size_t n_vertices) noexcept {
  const std::size_t slash = token.find('/');
  long long idx = 0;
  if (!parse_long(token.substr(0, slash), idx) || idx == 0) return -1;
  if (idx < 0) {
    idx += static_cast<long long>(n_vertices);  // -1 is the last vertex defined so far
    return idx >= 0 ? idx : -1;
  }
  return idx - 1;  // range checked once every vertex has been read (forward references)
}

inline bool obj_ignored_statement(std::string_view kw) noexcept {
  static constexpr std::string_view kIgnored[] = {
      "vt",         "vn",    "vp",     "g",      "o",     "s",        "usemtl",   "mtllib",
      "l",          "p",     "cstype", "deg",    "bmat",  "step",     "curv",     "curv2",
      "surf",       "parm",  "trim",   "hole",   "scrv",  "sp",       "end",      "con",
      "mg",         "lod",   "maplib", "usemap", "bevel", "c_interp", "d_interp", "trace_obj",
      "shadow_obj", "ctech", "stech",  "call",   "csh"};
  for (std::string_view k : kIgnored) {
    if (kw == k) return true;
  }
  return false;
}

inline std::string parse_obj_text(std::string_view text, const std::string& name,
                                  TriangleMesh& mesh) {
  std::vector<std::uint32_t> face;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  const auto fail = [&](const std::string& what) {
    return prefix(name) + "malformed OBJ at line " + std::to_string(line_no) + ": " + what;
  };
  long long max_ref = -1;
  while (pos < text.size()) {
    ++line_no;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    Tokenizer tok(line);
    const std::string_view kw = tok.next();
    if (kw.empty()) continue;
    if (kw == "v") {
      Eigen::Vector3d p;
      int count = 0;
      for (std::string_view t = tok.next(); !t.empty(); t = tok.next(), ++count) {
        double value = 0.0;
        if (!parse_double(t, value)) return fail("bad vertex coordinate '" + printable(t) + "'");
        if (count < 3) p[count] = value;
      }
      if (count < 3) return fail("a vertex needs 3 coordinates, found " + std::to_string(count));
      mesh.vertices.push_back(p);
    } else if (kw == "f") {
      face.clear();
      for (std::string_view t = tok.next(); !t.empty(); t = tok.next()) {
        const long long idx = obj_vertex_ref(t, mesh.vertices.size());
        if (idx < 0 || idx > static_cast<long long>(UINT32_MAX)) {
          return fail("bad face vertex reference '" + printable(t) + "'");
        }
        max_ref = std::max(max_ref, idx);
        face.push_back(static_cast<std::uint32_t>(idx));
      }
      if (face.size() < 3) return fail("a face needs at least 3 vertices");
      for (std::size_t k = 1; k + 1 < face.size(); ++k) {
        mesh.triangles.push_back({face[0], face[k], face[k + 1]});
      }
    } else if (!obj_ignored_statement(kw)) {
      return fail("unknown statement '" + printable(kw) + "'");
    }
  }
  if (mesh.triangles.empty()) return prefix(name) + "OBJ contains no faces";
  if (max_ref >= static_cast<long long>(mesh.vertices.size())) {
    return prefix(name) + "OBJ face refers to vertex " + std::to_string(max_ref + 1) +
           " but only " + std::to_string(mesh.vertices.size()) + " vertices are defined";
  }
  return {};
}

inline std::string lower_extension(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace detail::mesh_io

//! Parse STL bytes (ASCII or binary, detected from the content). `name` is used in messages.
//! @return empty on success, else the error message; `mesh` is empty on failure.
[[nodiscard]] inline std::string parse_stl(std::string_view bytes, const std::string& name,
                                           TriangleMesh& mesh) noexcept {
  namespace io = detail::mesh_io;
  mesh = TriangleMesh{};
  try {
    if (bytes.empty()) return io::prefix(name) + "is empty";
    const bool binary_size_ok =
        bytes.size() >= 84 &&
        84 + 50 * static_cast<std::uint64_t>(
                      io::read_le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80)) ==
            bytes.size();
    std::size_t first = 0;
    while (first < bytes.size() && io::is_space(bytes[first])) ++first;
    const bool says_solid =
        bytes.size() - first >= 5 && io::iequals(bytes.substr(first, 5), "solid");
    std::string err;
    if (says_solid) {
      err = io::parse_stl_ascii(bytes, name, mesh);
      if (err.empty()) return err;
      mesh = TriangleMesh{};
      if (!binary_size_ok) return err;
    }
    if (binary_size_ok) {
      err = io::parse_stl_binary(bytes, name, mesh);
      if (!err.empty()) mesh = TriangleMesh{};
      return err;
    }
    if (bytes.size() < 84) {
      return io::prefix(name) + "malformed STL: no 'solid' header and only " +
             std::to_string(bytes.size()) + " bytes (a binary STL has at least 84)";
    }
    const std::uint32_t n =
        io::read_le32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    return io::prefix(name) + "malformed STL: no 'solid' header, and as binary STL the header's " +
           std::to_string(n) + " triangles need " +
           std::to_string(84 + 50 * static_cast<std::uint64_t>(n)) + " bytes but the file has " +
           std::to_string(bytes.size());
  } catch (const std::bad_alloc&) {
    mesh = TriangleMesh{};
    return "mesh file '" + name + "': out of memory";
  } catch (...) {
    mesh = TriangleMesh{};
    return "mesh file: unexpected error while parsing";
  }
}

//! Parse Wavefront OBJ text. `name` is used in messages.
//! @return empty on success, else the error message; `mesh` is empty on failure.
[[nodiscard]] inline std::string parse_obj(std::string_view text, const std::string& name,
                                           TriangleMesh& mesh) noexcept {
  mesh = TriangleMesh{};
  try {
    if (text.empty()) return detail::mesh_io::prefix(name) + "is empty";
    std::string err = detail::mesh_io::parse_obj_text(text, name, mesh);
    if (!err.empty()) mesh = TriangleMesh{};
    return err;
  } catch (const std::bad_alloc&) {
    mesh = TriangleMesh{};
    return "mesh file '" + name + "': out of memory";
  } catch (...) {
    mesh = TriangleMesh{};
    return "mesh file: unexpected error while parsing";
  }
}

//! Load a mesh file; the format comes from the extension (`.stl`, `.obj`, any case).
//! @return empty on success, else a message naming `path` and the problem.
[[nodiscard]] inline std::string load_mesh(const std::string& path, TriangleMesh& mesh) noexcept {
  namespace io = detail::mesh_io;
  mesh = TriangleMesh{};
  try {
    const std::string ext = io::lower_extension(path);
    if (ext != "stl" && ext != "obj") {
      return io::prefix(path) + "unsupported format '." + ext + "' (expected .stl or .obj)";
    }
    std::error_code fs_err;
    if (std::filesystem::is_directory(path, fs_err)) return io::prefix(path) + "is a directory";
    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      const int e = errno;
      return io::prefix(path) + "cannot open" +
             (e != 0 ? " (" + std::generic_category().message(e) + ")" : std::string());
    }
    std::string bytes;
    char buf[1 << 16];
    constexpr std::size_t kMaxBytes = std::size_t{1} << 31;  // 2 GiB: refuse absurd inputs
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
      bytes.append(buf, static_cast<std::size_t>(in.gcount()));
      if (bytes.size() > kMaxBytes) return io::prefix(path) + "is larger than 2 GiB";
      if (in.eof()) break;
    }
    if (in.bad()) return io::prefix(path) + "cannot read (I/O error or a directory)";
    if (bytes.empty()) return io::prefix(path) + "is empty";
    return ext == "stl" ? parse_stl(bytes, path, mesh) : parse_obj(bytes, path, mesh);
  } catch (const std::bad_alloc&) {
    mesh = TriangleMesh{};
    return "mesh file '" + path + "': out of memory";
  } catch (...) {
    mesh = TriangleMesh{};
    return "mesh file '" + path + "': unexpected error while reading";
  }
}

}  // namespace sbmpo::spacecraft
