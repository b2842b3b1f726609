#include "autonomy/odometry/plane_voxel_map.hpp"

namespace rtr::odometry {
namespace {
constexpr int kInitialTableLog2 = 12;
}  // namespace

PlaneVoxelMap::PlaneVoxelMap(double voxel_size_m, int lifetime_scans)
    : voxel_size_m_(voxel_size_m),
      lifetime_scans_(lifetime_scans),
      table_(std::size_t{1} << kInitialTableLog2),
      table_shift_(64 - kInitialTableLog2),
      grid_(kGridCellM, kGridCellsPerSide) {}

std::size_t PlaneVoxelMap::home(const VoxelKey& key) const {
  // Fibonacci hashing of the spatial hash: its high bits index the table.
  return static_cast<std::size_t>((VoxelKeyHash{}(key)*0x9E3779B97F4A7C15ull) >> table_shift_);
}

std::size_t PlaneVoxelMap::find(const VoxelKey& key) const {
  const std::size_t mask = table_.size() - 1;
  std::size_t b = home(key);
  while (table_[b].slot >= 0 && !(table_[b].key == key)) b = (b + 1) & mask;
  return b;
}

void PlaneVoxelMap::eraseBucket(std::size_t hole) {
  // Backward-shift deletion: later entries of the probe run move into the hole unless their home
  // lies cyclically in (hole, j].
  const std::size_t mask = table_.size() - 1;
  for (std::size_t j = (hole + 1) & mask; table_[j].slot >= 0; j = (j + 1) & mask) {
    const std::size_t h = home(table_[j].key);
    const bool stays = hole <= j ? (hole < h && h <= j) : (hole < h || h <= j);
    if (stays) continue;
    table_[hole] = table_[j];
    hole = j;
  }
  table_[hole].slot = -1;
}

void PlaneVoxelMap::grow() {
  std::vector<Bucket> old = std::move(table_);
  table_.assign(old.size() * 2, Bucket{});
  --table_shift_;
  for (const Bucket& b : old) {
    if (b.slot >= 0) table_[find(b.key)] = b;
  }
}

int PlaneVoxelMap::newSlot() {
  if (!free_.empty()) {
    const int s = free_.back();
    free_.pop_back();
    return s;
  }
  point_.emplace_back();
  normal_.emplace_back();
  projection_.emplace_back();
  key_.emplace_back();
  last_seen_.push_back(-1);
  return static_cast<int>(point_.size()) - 1;
}

void PlaneVoxelMap::insert(const std::vector<Vec3>& points_world,
                           const std::vector<Vec3>& normals_world, std::int64_t scan_index) {
  const bool with_normals = normals_world.size() == points_world.size();
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    const Vec3& p = points_world[i];
    const VoxelKey key = VoxelKey::of(p, voxel_size_m_);
    std::size_t b = find(key);
    if (table_[b].slot >= 0) {
      last_seen_[static_cast<std::size_t>(table_[b].slot)] = scan_index;
      continue;
    }
    if (2 * (size() + 1) > table_.size()) {  // load factor at most 1/2
      grow();
      b = find(key);
    }
    const int slot = newSlot();
    const auto s = static_cast<std::size_t>(slot);
    table_[b] = {key, slot};
    point_[s] = p;
    normal_[s] = with_normals ? normals_world[i] : Vec3::Zero();
    projection_[s] = normal_[s] * normal_[s].transpose();  // IcpMap's P_m
    key_[s] = key;
    last_seen_[s] = scan_index;
    grid_.insert(slot, p);
  }
}

void PlaneVoxelMap::prune(std::int64_t scan_index) {
  for (std::size_t s = 0; s < last_seen_.size(); ++s) {
    if (last_seen_[s] < 0 || scan_index - last_seen_[s] < lifetime_scans_) continue;
    eraseBucket(find(key_[s]));
    grid_.erase(static_cast<int>(s), point_[s]);
    last_seen_[s] = -1;
    free_.push_back(static_cast<int>(s));
  }
}

std::vector<Vec3> PlaneVoxelMap::points() const {
  std::vector<Vec3> out;
  out.reserve(size());
  for (std::size_t s = 0; s < point_.size(); ++s) {
    if (last_seen_[s] >= 0) out.push_back(point_[s]);
  }
  return out;
}

std::vector<Vec3> PlaneVoxelMap::normals() const {
  std::vector<Vec3> out;
  out.reserve(size());
  for (std::size_t s = 0; s < normal_.size(); ++s) {
    if (last_seen_[s] >= 0) out.push_back(normal_[s]);
  }
  return out;
}

void PlaneVoxelMap::clear() {
  table_.assign(table_.size(), Bucket{});
  point_.clear();
  normal_.clear();
  projection_.clear();
  key_.clear();
  last_seen_.clear();
  free_.clear();
  grid_.clear();
}

}  // namespace rtr::odometry
