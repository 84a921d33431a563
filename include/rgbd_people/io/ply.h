// PLY (Stanford polygon file format 1.0) point clouds, without PCL (docs/formats-pcd.md, "PLY"): the
// vertex element's x y z, colour (red green blue) and label; other elements (faces) and properties are
// read past and dropped.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "rgbd_people/io/pcd.h"

namespace rgbd_people {

/// The three formats of PLY 1.0.
enum class PlyEncoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// "ascii", "binary_little_endian" or "binary_big_endian".
const char* plyEncodingName(PlyEncoding encoding);

/// A parsed PLY file's vertices.
struct PlyCloud {
  std::string source;                                   ///< file name (or buffer name) for messages
  PlyEncoding encoding = PlyEncoding::BinaryLittleEndian;  ///< format the file used
  PointCloudXYZRGB cloud;   ///< one entry per vertex; bgr from red green blue, label from `label`
  std::vector<std::string> comments;                    ///< `comment` lines (the text after the keyword)
};

/// Parses a whole PLY file held in memory; `source` names it in errors. The header must start with
/// `ply`, give `format ... 1.0` and end with `end_header`; the `vertex` element must have scalar
/// properties x, y, z (any numeric type, read as float); red, green, blue (integers 0-255) and label
/// (an integer >= 0) are kept when present. Throws Error(source, problem) for a bad header, a
/// truncated body or a value that is not of its property's type.
PlyCloud parsePly(std::string_view bytes, const std::string& source);

/// Reads and parses a .ply file. Throws Error(path, ...) when it is missing or bad.
PlyCloud readPlyFile(const std::string& path);

/// Encodes vertices as PLY 1.0: float x y z, [uchar red green blue], [uint label], the comments.
/// Floats are written exactly (ascii: their shortest representation). Throws Error(source, ...) when
/// the colour or label counts differ from the points' or a comment holds a line break.
std::string encodePly(const PlyCloud& cloud, PlyEncoding encoding);

/// Writes a cloud as a PLY file atomically.
void writePly(const std::string& path, const PlyCloud& cloud, PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

}  // namespace rgbd_people
