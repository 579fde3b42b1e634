#include "sorts/cost_map.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <zlib.h>

namespace sorts {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr uint32_t kMaxCells = 1u << 14;  // per axis: guards against garbage headers

[[noreturn]] void fail(const std::string& source, size_t offset, const std::string& why) {
  throw std::runtime_error(source + ": byte " + std::to_string(offset) + ": " + why);
}

// Fields are decoded byte by byte, so the file reads the same on any host.
uint32_t read_u32(const std::vector<uint8_t>& b, size_t at) {
  return static_cast<uint32_t>(b[at]) | static_cast<uint32_t>(b[at + 1]) << 8 |
         static_cast<uint32_t>(b[at + 2]) << 16 | static_cast<uint32_t>(b[at + 3]) << 24;
}

double read_f64(const std::vector<uint8_t>& b, size_t at) {
  uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = bits << 8 | b[at + static_cast<size_t>(i)];
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

}  // namespace

constexpr char CostMap::kMagic[8];

CostMap CostMap::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open cost-map file");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return from_bytes(bytes, path);
}

CostMap CostMap::from_bytes(const std::vector<uint8_t>& b, const std::string& source) {
  if (b.size() < kFixedHeaderBytes)
    fail(source, b.size(), "file too short for a cost-map header (" + std::to_string(b.size()) + " bytes)");
  if (std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) fail(source, 0, "not a cost-map file (bad magic)");
  const uint32_t version = read_u32(b, 8);
  if (version != 1 && version != kVersion)
    fail(source, 8, "unsupported cost-map version " + std::to_string(version) + " (expected 1 or 2)");
  const char* names[] = {"nx", "ny", "n_alt", "n_heading", "n_wind"};
  uint32_t dims[5];
  for (int i = 0; i < 5; ++i) {
    dims[i] = read_u32(b, 12 + 4 * static_cast<size_t>(i));
    if (dims[i] == 0 || dims[i] > kMaxCells)
      fail(source, 12 + 4 * static_cast<size_t>(i), std::string(names[i]) + " = " + std::to_string(dims[i]) + " out of range");
  }
  if (dims[4] > 2) fail(source, 28, "n_wind must be 1 or 2, found " + std::to_string(dims[4]));

  CostMap m;
  m.nx_ = static_cast<int>(dims[0]);
  m.ny_ = static_cast<int>(dims[1]);
  m.n_alt_ = static_cast<int>(dims[2]);
  m.n_heading_ = static_cast<int>(dims[3]);
  m.n_wind_ = static_cast<int>(dims[4]);
  m.cell_size_ = read_f64(b, 32);
  m.origin_x_ = read_f64(b, 40);
  m.origin_y_ = read_f64(b, 48);
  m.field_elevation_ = read_f64(b, 56);
  m.clip_count_ = read_f64(b, 64);
  if (!(m.cell_size_ > 0.0) || !std::isfinite(m.cell_size_)) fail(source, 32, "cell size must be positive and finite");
  if (!std::isfinite(m.origin_x_) || !std::isfinite(m.origin_y_) || !std::isfinite(m.field_elevation_))
    fail(source, 40, "origin and field elevation must be finite");

  const size_t edges_bytes = 8 * (static_cast<size_t>(m.n_alt_) + 1);
  const size_t header = kFixedHeaderBytes + edges_bytes;
  const size_t cells = static_cast<size_t>(m.nx_) * m.ny_ * m.n_alt_ * m.n_heading_ * m.n_wind_;
  if (b.size() < header) fail(source, b.size(), "file too short for its altitude band edges");
  m.band_edges_.resize(static_cast<size_t>(m.n_alt_) + 1);
  for (size_t i = 0; i < m.band_edges_.size(); ++i) {
    const size_t at = kFixedHeaderBytes + 8 * i;
    m.band_edges_[i] = read_f64(b, at);
    if (!std::isfinite(m.band_edges_[i]) || (i > 0 && !(m.band_edges_[i] > m.band_edges_[i - 1])))
      fail(source, at, "altitude band edges must be finite and strictly increasing");
  }
  if (version == 1) {  // raw values
    if (b.size() != header + cells)
      fail(source, header, "file is " + std::to_string(b.size()) + " bytes, header says " +
                               std::to_string(header + cells) + " (" + std::to_string(header) + " header + " +
                               std::to_string(cells) + " values)");
    m.values_.assign(b.begin() + static_cast<std::ptrdiff_t>(header), b.end());
  } else {  // zlib-compressed values
    m.values_.resize(cells);
    uLongf out_size = static_cast<uLongf>(cells);
    const int rc = uncompress(m.values_.data(), &out_size, b.data() + header, static_cast<uLong>(b.size() - header));
    if (rc != Z_OK || out_size != cells)
      fail(source, header, "compressed values do not inflate to the " + std::to_string(cells) +
                               " cells the header says (zlib code " + std::to_string(rc) + ")");
  }
  return m;
}

long CostMap::cell_index(double x, double y, double z, double heading, double wind_sign) const noexcept {
  // NaN fails every comparison below, so NaN inputs fall out as "outside".
  const double fx = std::floor((x - origin_x_) / cell_size_);
  const double fy = std::floor((y - origin_y_) / cell_size_);
  if (!(fx >= 0.0 && fx < nx_ && fy >= 0.0 && fy < ny_)) return -1;
  const double agl = z - field_elevation_;
  if (!(agl >= band_edges_.front() && agl < band_edges_.back())) return -1;
  if (!std::isfinite(heading) || std::isnan(wind_sign)) return -1;
  // Bands are half-open [edge_i, edge_i+1); the first edge above agl closes its band.
  const int band = static_cast<int>(std::upper_bound(band_edges_.begin(), band_edges_.end(), agl) -
                                    band_edges_.begin()) - 1;
  // Heading sectors are centred on k * 360/n degrees (sector 0 around +x).
  const double width = kTwoPi / n_heading_;
  double a = std::fmod(heading + 0.5 * width, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  const int sector = static_cast<int>(std::floor(a / width)) % n_heading_;
  const int wind = n_wind_ == 2 && wind_sign >= 0.0 ? 1 : 0;
  return ((((static_cast<long>(wind) * n_heading_ + sector) * n_alt_ + band) * ny_ + static_cast<long>(fy)) * nx_) +
         static_cast<long>(fx);
}

double CostMap::lookup(double x, double y, double z, double heading, double wind_sign) const noexcept {
  const long i = cell_index(x, y, z, heading, wind_sign);
  return i < 0 ? 0.0 : values_[static_cast<size_t>(i)] / 255.0;
}

}  // namespace sorts
