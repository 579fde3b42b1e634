#include "sorts/terrain_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sorts/airport.h"
#include "sorts/primitive_library.h"

namespace sorts {

namespace {

// The floor of one runway in its final's frame, with everything that does
// not depend on the sample computed once (prune_terrain calls it for up to
// 252 x 20 samples per tree expansion).
struct RunwayFloor {
  Eigen::Vector2d threshold, direction;
  double length, strip, height, threshold_height, floor_slope, corridor_slope;

  RunwayFloor(const Airport& airport, int runway, const TerrainClearance& terrain) {
    const Runway& rwy = airport.runway(runway, "terrain clearance");
    threshold = rwy.threshold;
    direction = rwy.direction();
    length = rwy.length;
    strip = airport.runway_use.strip_half_width;
    height = terrain.height;
    threshold_height = terrain.threshold_height;
    floor_slope = std::tan(terrain.floor_angle);
    corridor_slope = std::tan(terrain.corridor_angle);
  }

  // Same frame as sorts::final_coordinates: along > 0 before the threshold.
  double at(double x, double y) const {
    const double rx = x - threshold.x(), ry = y - threshold.y();
    const double along = -(rx * direction.x() + ry * direction.y());
    const double cross = std::abs(direction.x() * ry - direction.y() * rx);
    if (along <= 0.0 && along >= -length && cross <= strip) return -std::numeric_limits<double>::infinity();
    if (along > 0.0 && cross <= strip + along * corridor_slope) return std::min(height, threshold_height + along * floor_slope);
    return height;
  }
};

}  // namespace

double terrain_floor(const Airport& airport, int runway, const TerrainClearance& terrain,
                     const Eigen::Vector3d& position) {
  return RunwayFloor(airport, runway, terrain).at(position.x(), position.y());
}

int prune_terrain(const Airport& airport, int runway, const TerrainClearance& terrain,
                  const SuccessorTrajectories& successors, uint8_t* conflict) {
  if (!terrain.enabled()) return 0;
  const RunwayFloor floor(airport, runway, terrain);
  const int rows = static_cast<int>(successors.z.rows());
  const int samples = static_cast<int>(successors.z.cols());
  const double ground = airport.field_elevation;
  int marked = 0;
  for (int a = 0; a < rows; ++a) {
    if (conflict[a]) continue;
    const double start = successors.z(a, 0);
    // Cheap test first: a row that never goes below both its start and the
    // highest floor anywhere cannot break it.
    if (successors.z.row(a).minCoeff() >= std::min(start, ground + terrain.height)) continue;
    for (int k = 1; k < samples; ++k) {
      const double z = successors.z(a, k);
      if (z >= start) continue;
      if (z - ground < floor.at(successors.x(a, k), successors.y(a, k))) {
        conflict[a] = 1;
        ++marked;
        break;
      }
    }
  }
  return marked;
}

}  // namespace sorts
