#pragma once
// Submap: a copy of the odometry's sliding map taken at a teach vertex and expressed in that
// vertex's frame (docs/method.md §4). Two payload kinds: a radar submap holds planar points (x, y
// in m; the radar is a 2-D sensor); a LiDAR submap (docs/method.md §12) holds 3-D points with the
// unit normal of the surface at each, for point-to-plane localization.
//
// Invariant: points lie on the 1 cm storage grid (kResolutionM) and are sorted by (x, y), so the
// in-memory submap equals what the map store writes and reads back, bit for bit. The 1 cm
// quantisation (uniform error, sigma 2.9 mm) is far below the 0.5 m voxel of the sliding map it
// copies and the radar's 4.4 cm range bins.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "autonomy/common/lie_types.hpp"

namespace rtr::mapping {

using VertexId = std::int64_t;
using SubmapId = std::int64_t;

struct Submap {
  static constexpr double kResolutionM = 0.01;
  /// int16 at 1 cm: coordinates within +/- 327.67 m of the vertex (radar range is 75 m).
  static constexpr double kMaxAbsCoordinateM = 327.67;

  enum class Kind { kRadar, kLidar };

  SubmapId id = -1;
  VertexId vertex_id = -1;  ///< The vertex whose frame the points are expressed in.
  Kind kind = Kind::kRadar;
  std::vector<Vec2> points;  ///< kRadar: in frame vertex_<vertex_id> (m); quantised and sorted.
  /// kLidar: points in frame vertex_<vertex_id> (m) on the 1 cm grid, sorted by (x, y, z), and
  /// their unit normals (one per point), quantised as encodeLidarSubmap() stores them.
  std::vector<Vec3> points3;
  std::vector<Vec3> normals;

  std::size_t numPoints() const { return kind == Kind::kLidar ? points3.size() : points.size(); }

  /// Quantises `points_vertex` to the grid, drops points beyond kMaxAbsCoordinateM and exact
  /// duplicates, and sorts: the canonical form every Submap holds.
  static Submap fromPoints(SubmapId id, VertexId vertex_id, std::span<const Vec2> points_vertex);
  /// The canonical LiDAR submap of points and normals (vertex frame): quantised, points beyond
  /// kMaxAbsCoordinateM (or with a zero or non-finite normal) dropped, sorted, of points sharing
  /// a cell the one whose quantised normal is least kept: the same submap for any input order.
  static Submap fromLidarPoints(SubmapId id, VertexId vertex_id,
                                std::span<const Vec3> points_vertex,
                                std::span<const Vec3> normals_vertex);
};

/// A LiDAR submap's points and normals.
struct LidarSubmapPoints {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

/// The binary form of a LiDAR submap (little-endian), the RSM1 layout with its own magic:
///   magic "RSL1" | u16 format version (1) | u16 flags (0) | u32 point count |
///   u32 CRC-32 (IEEE) of the payload | payload
/// Payload per point, sorted by (x, y, z) on the 1 cm grid: x as an unsigned LEB128 varint of the
/// increase over the previous point's x (the first from -32768 cm), y and z as zigzag LEB128
/// varints of their cells, then the normal in the octahedral encoding (Cigolle et al. 2014,
/// "A Survey of Efficient Representations for Independent Unit Vectors") as two u16 (about
/// 0.005 deg apart): about 8 bytes a point.
std::vector<std::uint8_t> encodeLidarSubmap(std::span<const Vec3> points,
                                            std::span<const Vec3> normals);
/// Decodes encodeLidarSubmap(); throws std::runtime_error with a reason on any inconsistency.
LidarSubmapPoints decodeLidarSubmap(std::span<const std::uint8_t> blob);
/// The payload kind of a stored submap blob, from its magic; throws for an unknown magic.
Submap::Kind submapBlobKind(std::span<const std::uint8_t> blob);

/// The compact binary form of a submap's points, as stored in the map file (little-endian):
///   magic "RSM1" | u16 format version (1) | u16 flags (0) | u32 point count |
///   u32 CRC-32 (IEEE) of the payload | payload
/// Payload: points in (x, y) order; x as an unsigned LEB128 varint of the increase over the
/// previous point's x (in cm; the first point's x is taken relative to -32768 cm), y as a zigzag
/// LEB128 varint of the y cell (cm). Sorted x makes most increments one byte, so a point costs
/// about 3 bytes instead of the 4 of raw int16 pairs.
std::vector<std::uint8_t> encodeSubmapPoints(std::span<const Vec2> points);

/// Decodes encodeSubmapPoints(); throws std::runtime_error with a reason ("bad magic", "checksum
/// mismatch", ...) on any inconsistency.
std::vector<Vec2> decodeSubmapPoints(std::span<const std::uint8_t> blob);

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), the checksum of the blob payload.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

}  // namespace rtr::mapping
