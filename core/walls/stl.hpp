#pragma once
/// STL triangle files (binary and ASCII) for mesh walls, with the placement applied at load:
///   x_world = rotation (scale x_file) + translation_m.
/// A bad file throws std::invalid_argument naming the file, the triangle (0-based, in file
/// order) and the problem: "tool.stl: triangle 17: degenerate (zero area)".

#include <string>
#include <vector>

#include "core/quaternion.hpp"
#include "core/vec3.hpp"

namespace soilcal::core {

/// One triangle, vertices counter-clockwise seen from the side its normal points to.
struct Triangle {
  Vec3 a{}, b{}, c{};
};

/// Where a file's triangles go: scaled about the file's origin, then rotated, then translated.
struct StlPlacement {
  double scale = 1.0;     ///< > 0, e.g. 1e-3 for a file in millimetres
  Quaternion rotation{};  ///< file frame -> world (unit)
  Vec3 translation_m{};
};

/// Reads `path` (binary if its size is 84 + 50 n bytes for the n it declares, else ASCII) and
/// places it. Checks every triangle: finite vertices, non-zero area; an empty file is refused.
std::vector<Triangle> load_stl(const std::string& path, const StlPlacement& placement = {});

/// The same from the bytes of a file; `name` is the file name used in messages.
std::vector<Triangle> parse_stl(const std::string& bytes, const std::string& name, const StlPlacement& placement = {});

/// Writes binary STL (80-byte header, little-endian float32; the stored normals are the faces').
void write_stl_binary(const std::string& path, const std::vector<Triangle>& triangles);

/// Writes ASCII STL ("solid <name>" ... "endsolid <name>") with 9 significant digits.
void write_stl_ascii(const std::string& path, const std::vector<Triangle>& triangles,
                     const std::string& solid_name = "soilcal");

/// Throws (as for a bad file) unless every vertex is finite and every triangle has an area:
/// "<name>: triangle k: degenerate (zero area; ...)".
void validate_triangles(const std::vector<Triangle>& triangles, const std::string& name);

/// Unit normal of a triangle by the right-hand rule (zero for a degenerate one).
Vec3 face_normal(const Triangle& t);

}  // namespace soilcal::core
