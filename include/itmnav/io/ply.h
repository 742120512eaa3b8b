// PLY meshes and point clouds: ascii, binary little- and big-endian (read), ascii and binary
// little-endian (write), with any extra scalar per-vertex and per-face properties.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::io {

struct PlyWriteOptions {
  bool binary = true;              ///< binary_little_endian, else ascii
  bool double_coordinates = false; ///< x,y,z as double instead of float
  std::vector<std::string> comments;  ///< extra header comment lines
};

/// Reads vertices (x, y, z), faces (`vertex_indices` or `vertex_index`; polygons are split into
/// fans) and every other scalar vertex/face property into the mesh's attribute maps. Other
/// elements are skipped. Throws FileError / ParseError (with line or byte offset).
/// Header comments are appended to `comments` when given.
TriangleMesh readPly(const std::string& path, std::vector<std::string>* comments = nullptr);

/// The mesh held in `data`, PLY bytes (an Atlas payload); `path` names it in errors.
TriangleMesh plyFromBytes(std::string_view data, const std::string& path = "mesh", std::vector<std::string>* comments = nullptr);
/// Writes atomically (temporary + rename). Attribute columns must match the element counts.
void writePly(const std::string& path, const TriangleMesh& mesh, const PlyWriteOptions& options = {});
/// The bytes writePly() writes (`path` names the mesh in errors only).
std::string plyBytes(const TriangleMesh& mesh, const PlyWriteOptions& options = {}, const std::string& path = "mesh");

/// The header of a PLY file: format and element counts, without reading the body.
struct PlyHeaderInfo {
  std::string format;  ///< "ascii", "binary_little_endian" or "binary_big_endian"
  std::size_t vertices = 0, faces = 0;
};
PlyHeaderInfo readPlyHeader(const std::string& path);

}  // namespace itmnav::io
