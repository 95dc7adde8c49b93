#pragma once
// STL files <-> TriangleMesh (contact/tessellation.h), for user-supplied part meshes and for
// exporting tessellated parts.
//
// STL has no units and no shared vertices. Reading welds vertices whose coordinates are
// bit-identical (what every STL writer produces for a shared corner) and multiplies the
// coordinates by `scale` (e.g. 1e-3 for a file in millimetres). The facet normals in the
// file are ignored: orientation comes from the vertex order (counter-clockwise seen from
// outside), as the format specifies. A facet whose corners weld to fewer than three distinct
// vertices is dropped (it has no area and no orientation). Meshes read this way carry no
// feature names.

#include <filesystem>
#include <string>
#include <string_view>

#include "contact/tessellation.h"

namespace finemotion::contact {

// Reads a binary or ASCII STL file. A file is binary when its size is exactly
// 84 + 50 * (the triangle count in bytes 80-83), else ASCII when it starts with "solid"
// (binary files may also start so). Throws io::InputError (a std::invalid_argument) naming
// the file, the line for ASCII, and the reason, for an unreadable file, a truncated or
// overlong binary file, a malformed or truncated ASCII file, a non-finite coordinate, or a
// file without facets; and std::invalid_argument for a scale that is not positive and finite.
TriangleMesh ReadStl(const std::filesystem::path& path, double scale = 1.0);

// The same for file contents already in memory; `source_name` stands in for the file name
// in messages.
TriangleMesh ParseStl(std::string_view bytes, std::string_view source_name, double scale = 1.0);

// The binary STL image of `mesh` (coordinates divided by `scale`, rounded to float as the
// format requires: about 1e-9 m on parts of 10 mm), with facet normals computed from the
// triangles. Demands indices in range; throws std::invalid_argument for a bad scale.
std::string ToBinaryStl(const TriangleMesh& mesh, double scale = 1.0);

// Writes ToBinaryStl(mesh, scale) to `path` atomically. Throws io::OutputError if the file
// cannot be written.
void WriteBinaryStl(const TriangleMesh& mesh, const std::filesystem::path& path,
                    double scale = 1.0);

}  // namespace finemotion::contact
