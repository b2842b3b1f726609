#include "autonomy/mapping/submap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace rtr::mapping {
namespace {

constexpr std::array<std::uint8_t, 4> kMagic = {'R', 'S', 'M', '1'};
constexpr std::array<std::uint8_t, 4> kLidarMagic = {'R', 'S', 'L', '1'};
constexpr std::uint16_t kLidarBlobVersion = 1;
constexpr std::uint16_t kBlobVersion = 1;
constexpr std::size_t kHeaderBytes = 4 + 2 + 2 + 4 + 4;
constexpr std::int32_t kCellOffset = 32768;  // first x increment is taken from -32768 cm

struct Cell {
  std::int32_t x;
  std::int32_t y;
  auto operator<=>(const Cell&) const = default;
};

std::int32_t toCell(double v) {
  return static_cast<std::int32_t>(std::lround(v / Submap::kResolutionM));
}
double fromCell(std::int32_t c) { return c * Submap::kResolutionM; }

void putU16(std::vector<std::uint8_t>& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}
void putU32At(std::vector<std::uint8_t>& out, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) out[at + k] = static_cast<std::uint8_t>(v >> (8 * k));
}
std::uint32_t getU32(std::span<const std::uint8_t> b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(b[at + k]) << (8 * k);
  return v;
}
std::uint16_t getU16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint16_t>(b[at] | (b[at + 1] << 8));
}

void putVarint(std::vector<std::uint8_t>& out, std::uint32_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(v));
}

std::uint32_t getVarint(std::span<const std::uint8_t> b, std::size_t& at) {
  std::uint32_t v = 0;
  for (int shift = 0; shift < 35; shift += 7) {
    if (at >= b.size()) throw std::runtime_error("truncated point data");
    const std::uint8_t byte = b[at++];
    v |= static_cast<std::uint32_t>(byte & 0x7F) << shift;
    if ((byte & 0x80) == 0) return v;
  }
  throw std::runtime_error("malformed varint in point data");
}

std::uint32_t zigzag(std::int32_t v) {
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31);
}
std::int32_t unzigzag(std::uint32_t v) {
  return static_cast<std::int32_t>(v >> 1) ^ -static_cast<std::int32_t>(v & 1);
}

std::vector<Cell> canonicalCells(std::span<const Vec2> points) {
  std::vector<Cell> cells;
  cells.reserve(points.size());
  for (const Vec2& p : points) {
    if (!(std::abs(p.x()) <= Submap::kMaxAbsCoordinateM &&
          std::abs(p.y()) <= Submap::kMaxAbsCoordinateM)) {
      continue;  // also drops NaN
    }
    cells.push_back({toCell(p.x()), toCell(p.y())});
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

}  // namespace

Submap Submap::fromPoints(SubmapId id, VertexId vertex_id, std::span<const Vec2> points_vertex) {
  Submap s;
  s.id = id;
  s.vertex_id = vertex_id;
  const auto cells = canonicalCells(points_vertex);
  s.points.reserve(cells.size());
  for (const Cell& c : cells) s.points.emplace_back(fromCell(c.x), fromCell(c.y));
  return s;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) c = table[(c ^ b) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<std::uint8_t> encodeSubmapPoints(std::span<const Vec2> points) {
  const auto cells = canonicalCells(points);
  std::vector<std::uint8_t> out(kMagic.begin(), kMagic.end());
  putU16(out, kBlobVersion);
  putU16(out, 0);
  putU32(out, static_cast<std::uint32_t>(cells.size()));
  putU32(out, 0);  // checksum, filled below
  out.reserve(kHeaderBytes + 3 * cells.size());
  std::int32_t prev_x = -kCellOffset;
  for (const Cell& c : cells) {
    putVarint(out, static_cast<std::uint32_t>(c.x - prev_x));
    putVarint(out, zigzag(c.y));
    prev_x = c.x;
  }
  putU32At(out, 12, crc32(std::span(out).subspan(kHeaderBytes)));
  return out;
}

std::vector<Vec2> decodeSubmapPoints(std::span<const std::uint8_t> blob) {
  if (blob.size() < kHeaderBytes) throw std::runtime_error("submap blob shorter than its header");
  if (!std::equal(kMagic.begin(), kMagic.end(), blob.begin()))
    throw std::runtime_error("submap blob has a bad magic");
  const std::uint16_t version = getU16(blob, 4);
  if (version != kBlobVersion) {
    throw std::runtime_error("submap blob format version " + std::to_string(version) +
                             " is not supported (this build reads version " +
                             std::to_string(kBlobVersion) + ")");
  }
  const std::uint32_t count = getU32(blob, 8);
  const auto payload = blob.subspan(kHeaderBytes);
  if (crc32(payload) != getU32(blob, 12)) throw std::runtime_error("submap blob checksum mismatch");
  if (count > payload.size())
    throw std::runtime_error("submap blob point count exceeds its payload");
  std::vector<Vec2> points;
  points.reserve(count);
  std::size_t at = 0;
  // The encoder writes the canonical form (Submap::fromPoints): cells within +/- kMaxCell,
  // sorted by (x, y) without duplicates. Anything else is a corrupt blob, and is refused here so
  // that a loaded submap keeps the invariant the rest of the stack relies on. x is accumulated in
  // 64 bits: a corrupt increment must not overflow.
  const std::int64_t max_cell = toCell(Submap::kMaxAbsCoordinateM);
  std::int64_t x = -kCellOffset;
  std::int64_t prev_x = 0, prev_y = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    x += getVarint(payload, at);
    const std::int32_t y = unzigzag(getVarint(payload, at));
    if (x < -max_cell || x > max_cell || std::abs(std::int64_t{y}) > max_cell) {
      throw std::runtime_error("submap blob point " + std::to_string(i) +
                               " lies beyond +/-327.67 m");
    }
    if (i > 0 && x == prev_x && y <= prev_y) {
      throw std::runtime_error("submap blob points are not sorted (point " + std::to_string(i) +
                               ")");
    }
    prev_x = x;
    prev_y = y;
    points.emplace_back(fromCell(static_cast<std::int32_t>(x)), fromCell(y));
  }
  if (at != payload.size()) throw std::runtime_error("submap blob has trailing bytes");
  return points;
}

namespace {

struct LidarCell {
  std::int32_t x, y, z;
  std::uint16_t nu, nv;  // octahedral normal code
  auto operator<=>(const LidarCell& o) const {
    if (auto c = x <=> o.x; c != 0) return c;
    if (auto c = y <=> o.y; c != 0) return c;
    return z <=> o.z;
  }
  bool sameCell(const LidarCell& o) const { return x == o.x && y == o.y && z == o.z; }
};

double signNotZero(double v) { return v < 0.0 ? -1.0 : 1.0; }

std::uint16_t toCode(double v) {
  return static_cast<std::uint16_t>(std::lround((std::clamp(v, -1.0, 1.0) * 0.5 + 0.5) * 65535.0));
}
double fromCode(std::uint16_t c) { return c / 65535.0 * 2.0 - 1.0; }

// Octahedral encoding (Cigolle et al. 2014): project onto |x| + |y| + |z| = 1, fold the lower
// half over the diagonals.
std::pair<std::uint16_t, std::uint16_t> encodeNormal(const Vec3& n) {
  const Vec3 p = n / n.lpNorm<1>();
  double u = p.x(), v = p.y();
  if (p.z() < 0.0) {
    const double fu = (1.0 - std::abs(v)) * signNotZero(u);
    const double fv = (1.0 - std::abs(u)) * signNotZero(v);
    u = fu;
    v = fv;
  }
  return {toCode(u), toCode(v)};
}

Vec3 decodeNormal(std::uint16_t cu, std::uint16_t cv) {
  double u = fromCode(cu), v = fromCode(cv);
  const double z = 1.0 - std::abs(u) - std::abs(v);
  if (z < 0.0) {
    const double fu = (1.0 - std::abs(v)) * signNotZero(u);
    const double fv = (1.0 - std::abs(u)) * signNotZero(v);
    u = fu;
    v = fv;
  }
  return Vec3(u, v, z).normalized();
}

std::vector<LidarCell> canonicalLidarCells(std::span<const Vec3> points,
                                           std::span<const Vec3> normals) {
  std::vector<LidarCell> cells;
  cells.reserve(points.size());
  for (std::size_t i = 0; i < points.size() && i < normals.size(); ++i) {
    const Vec3& p = points[i];
    const Vec3& n = normals[i];
    if (!(p.cwiseAbs().maxCoeff() <= Submap::kMaxAbsCoordinateM)) continue;  // also drops NaN
    if (!n.allFinite() || !(n.lpNorm<1>() > 0.0)) continue;
    const auto [nu, nv] = encodeNormal(n);
    cells.push_back({toCell(p.x()), toCell(p.y()), toCell(p.z()), nu, nv});
  }
  // Of points sharing a cell the lowest normal code stays, whatever the input order (a sliding
  // map lists its voxels in its own order).
  std::sort(cells.begin(), cells.end(), [](const LidarCell& a, const LidarCell& b) {
    return std::tie(a.x, a.y, a.z, a.nu, a.nv) < std::tie(b.x, b.y, b.z, b.nu, b.nv);
  });
  cells.erase(std::unique(cells.begin(), cells.end(),
                          [](const LidarCell& a, const LidarCell& b) { return a.sameCell(b); }),
              cells.end());
  return cells;
}

}  // namespace

Submap Submap::fromLidarPoints(SubmapId id, VertexId vertex_id, std::span<const Vec3> points_vertex,
                               std::span<const Vec3> normals_vertex) {
  Submap s;
  s.id = id;
  s.vertex_id = vertex_id;
  s.kind = Kind::kLidar;
  const auto cells = canonicalLidarCells(points_vertex, normals_vertex);
  s.points3.reserve(cells.size());
  s.normals.reserve(cells.size());
  for (const LidarCell& c : cells) {
    s.points3.emplace_back(fromCell(c.x), fromCell(c.y), fromCell(c.z));
    s.normals.push_back(decodeNormal(c.nu, c.nv));
  }
  return s;
}

std::vector<std::uint8_t> encodeLidarSubmap(std::span<const Vec3> points,
                                            std::span<const Vec3> normals) {
  const auto cells = canonicalLidarCells(points, normals);
  std::vector<std::uint8_t> out(kLidarMagic.begin(), kLidarMagic.end());
  putU16(out, kLidarBlobVersion);
  putU16(out, 0);
  putU32(out, static_cast<std::uint32_t>(cells.size()));
  putU32(out, 0);  // checksum, filled below
  out.reserve(kHeaderBytes + 8 * cells.size());
  std::int32_t prev_x = -kCellOffset;
  for (const LidarCell& c : cells) {
    putVarint(out, static_cast<std::uint32_t>(c.x - prev_x));
    putVarint(out, zigzag(c.y));
    putVarint(out, zigzag(c.z));
    putU16(out, c.nu);
    putU16(out, c.nv);
    prev_x = c.x;
  }
  putU32At(out, 12, crc32(std::span(out).subspan(kHeaderBytes)));
  return out;
}

LidarSubmapPoints decodeLidarSubmap(std::span<const std::uint8_t> blob) {
  if (blob.size() < kHeaderBytes)
    throw std::runtime_error("LiDAR submap blob shorter than its header");
  if (!std::equal(kLidarMagic.begin(), kLidarMagic.end(), blob.begin())) {
    throw std::runtime_error("LiDAR submap blob has a bad magic");
  }
  const std::uint16_t version = getU16(blob, 4);
  if (version != kLidarBlobVersion) {
    throw std::runtime_error("LiDAR submap blob format version " + std::to_string(version) +
                             " is not supported (this build reads version " +
                             std::to_string(kLidarBlobVersion) + ")");
  }
  const std::uint32_t count = getU32(blob, 8);
  const auto payload = blob.subspan(kHeaderBytes);
  if (crc32(payload) != getU32(blob, 12))
    throw std::runtime_error("LiDAR submap blob checksum mismatch");
  // At least 7 bytes a point (three one-byte varints and two u16).
  if (count > payload.size() / 7)
    throw std::runtime_error("LiDAR submap blob point count exceeds its payload");
  LidarSubmapPoints out;
  out.points.reserve(count);
  out.normals.reserve(count);
  std::size_t at = 0;
  // Refuse anything but the canonical form (see decodeSubmapPoints): cells within the int16 range,
  // sorted by (x, y, z) without duplicates.
  const std::int64_t max_cell = toCell(Submap::kMaxAbsCoordinateM);
  std::int64_t x = -kCellOffset;
  std::int64_t prev_x = 0, prev_y = 0, prev_z = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    x += getVarint(payload, at);
    const std::int32_t y = unzigzag(getVarint(payload, at));
    const std::int32_t z = unzigzag(getVarint(payload, at));
    if (at + 4 > payload.size()) throw std::runtime_error("truncated point data");
    const std::uint16_t nu = getU16(payload, at), nv = getU16(payload, at + 2);
    at += 4;
    if (x < -max_cell || x > max_cell || std::abs(std::int64_t{y}) > max_cell ||
        std::abs(std::int64_t{z}) > max_cell) {
      throw std::runtime_error("LiDAR submap blob point " + std::to_string(i) +
                               " lies beyond +/-327.67 m");
    }
    if (i > 0 && x == prev_x && (y < prev_y || (y == prev_y && z <= prev_z))) {
      throw std::runtime_error("LiDAR submap blob points are not sorted (point " +
                               std::to_string(i) + ")");
    }
    prev_x = x;
    prev_y = y;
    prev_z = z;
    out.points.emplace_back(fromCell(static_cast<std::int32_t>(x)), fromCell(y), fromCell(z));
    out.normals.push_back(decodeNormal(nu, nv));
  }
  if (at != payload.size()) throw std::runtime_error("LiDAR submap blob has trailing bytes");
  return out;
}

Submap::Kind submapBlobKind(std::span<const std::uint8_t> blob) {
  if (blob.size() >= 4 && std::equal(kLidarMagic.begin(), kLidarMagic.end(), blob.begin())) {
    return Submap::Kind::kLidar;
  }
  if (blob.size() >= 4 && std::equal(kMagic.begin(), kMagic.end(), blob.begin())) {
    return Submap::Kind::kRadar;
  }
  throw std::runtime_error("submap blob has a bad magic");
}

}  // namespace rtr::mapping
