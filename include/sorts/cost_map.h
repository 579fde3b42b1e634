// The traffic cost map (the paper's v(s)): how often real traffic visits a
// cell of (x, y, altitude band, heading sector, wind sign), normalised to
// [0, 1]. Built from traffic data by `sorts costmap build` (Python) and
// stored in a compact little-endian binary file (see README, "Cost-map
// file"); the planner looks values up for every node it evaluates, so
// lookup is a few arithmetic operations and one array read, with no
// allocation and no exceptions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sorts/airport.h"

namespace sorts {

class CostMap {
 public:
  static constexpr char kMagic[8] = {'S', 'O', 'R', 'T', 'S', 'C', 'M', '\0'};
  static constexpr uint32_t kVersion = 2;  // values zlib-compressed; version 1 (raw) still loads
  static constexpr size_t kFixedHeaderBytes = 72;  // before the altitude band edges

  CostMap() = default;

  // Throws std::runtime_error naming the file and the byte offset of the
  // problem (bad magic, unknown version, bad dimensions or geometry, band
  // edges not increasing, file size not matching the header).
  static CostMap load(const std::string& path);
  static CostMap from_bytes(const std::vector<uint8_t>& bytes, const std::string& source);

  // Value in [0, 1] at map-frame position (x, y) [m], altitude z [m MSL],
  // ground-track heading [rad, CCW from +x, any range] and wind sign (only
  // the sign of wind_sign is used: >= 0 -> the "wind_x >= 0" slice, < 0 ->
  // the other; pass the wind_x component itself or +-1). Returns 0 outside
  // the grid, outside the altitude bands, and for any NaN input.
  double lookup(double x, double y, double z, double heading, double wind_sign) const noexcept;

  // Flat index of a cell in values(), or -1 when outside (same rules as lookup).
  long cell_index(double x, double y, double z, double heading, double wind_sign) const noexcept;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int num_altitude_bands() const { return n_alt_; }
  int num_heading_sectors() const { return n_heading_; }
  int num_wind_signs() const { return n_wind_; }
  double cell_size() const { return cell_size_; }
  double origin_x() const { return origin_x_; }  // [m] lower-left corner of cell (0, 0)
  double origin_y() const { return origin_y_; }
  double field_elevation() const { return field_elevation_; }
  double clip_count() const { return clip_count_; }  // visits mapped to 1.0 (information only)
  const std::vector<double>& band_edges_agl() const { return band_edges_; }  // [m], n_alt + 1
  // Values as stored: index ((((wind * n_heading + heading) * n_alt + band) * ny + iy) * nx + ix),
  // value / 255 is the cost-map value.
  const std::vector<uint8_t>& values() const { return values_; }

 private:
  int nx_ = 0, ny_ = 0, n_alt_ = 0, n_heading_ = 0, n_wind_ = 0;
  double cell_size_ = 0.0, origin_x_ = 0.0, origin_y_ = 0.0, field_elevation_ = 0.0, clip_count_ = 0.0;
  std::vector<double> band_edges_;
  std::vector<uint8_t> values_;
};

// The wind slice that holds the traffic of `runway` in use. The map sorts
// samples by the sign of the wind along x, and pilots land into the wind:
// a runway landed towards -x (26) is in use with wind_x >= 0 (+1), one
// landed towards +x (08) with wind_x < 0 (-1). The planner picks its slice
// by the runway in use, not by the wind: in calm air (wind_x = 0) the wind
// sign would always name runway 26's traffic.
inline int wind_sign_for_runway(const Runway& runway) { return runway.direction().x() < 0.0 ? +1 : -1; }

}  // namespace sorts
