// The cost map: the binary loader (on a small fixture file written here, in
// the documented format) and lookup, including out-of-grid and NaN inputs.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/cost_map.h"

#include <zlib.h>

namespace {

constexpr double kPi = 3.14159265358979323846;

void put_u32(std::vector<uint8_t>& b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void put_f64(std::vector<uint8_t>& b, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof v);
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<uint8_t>(bits >> (8 * i)));
}

// 4 x 3 cells of 100 m from (-200, -100), 2 bands [0, 100), [100, 300) m AGL
// over a 380 m field, 8 heading sectors, 2 wind signs; every value distinct
// modulo 256 so that a wrong index shows.
constexpr int kNx = 4, kNy = 3, kNalt = 2, kNh = 8, kNw = 2;
uint8_t value_at(int w, int h, int a, int iy, int ix) {
  return static_cast<uint8_t>(((((w * kNh + h) * kNalt + a) * kNy + iy) * kNx + ix) % 251);
}

std::vector<uint8_t> fixture_bytes() {
  std::vector<uint8_t> b(sorts::CostMap::kMagic, sorts::CostMap::kMagic + 8);
  put_u32(b, 1);
  for (uint32_t d : {kNx, kNy, kNalt, kNh, kNw}) put_u32(b, d);
  for (double v : {100.0, -200.0, -100.0, 380.0, 42.0}) put_f64(b, v);
  for (double e : {0.0, 100.0, 300.0}) put_f64(b, e);
  for (int w = 0; w < kNw; ++w)
    for (int h = 0; h < kNh; ++h)
      for (int a = 0; a < kNalt; ++a)
        for (int iy = 0; iy < kNy; ++iy)
          for (int ix = 0; ix < kNx; ++ix) b.push_back(value_at(w, h, a, iy, ix));
  return b;
}

std::string write_fixture(const std::vector<uint8_t>& bytes) {
  const std::string path = ::testing::TempDir() + "sorts_cost_map_fixture.bin";
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path;
}

std::string error_of(const std::vector<uint8_t>& bytes) {
  try {
    sorts::CostMap::from_bytes(bytes, "bad.bin");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CostMap, LoadsTheDocumentedFormat) {
  const sorts::CostMap m = sorts::CostMap::load(write_fixture(fixture_bytes()));
  EXPECT_EQ(m.nx(), kNx);
  EXPECT_EQ(m.ny(), kNy);
  EXPECT_EQ(m.num_altitude_bands(), kNalt);
  EXPECT_EQ(m.num_heading_sectors(), kNh);
  EXPECT_EQ(m.num_wind_signs(), kNw);
  EXPECT_DOUBLE_EQ(m.cell_size(), 100.0);
  EXPECT_DOUBLE_EQ(m.origin_x(), -200.0);
  EXPECT_DOUBLE_EQ(m.origin_y(), -100.0);
  EXPECT_DOUBLE_EQ(m.field_elevation(), 380.0);
  EXPECT_DOUBLE_EQ(m.clip_count(), 42.0);
  EXPECT_EQ(m.band_edges_agl(), (std::vector<double>{0.0, 100.0, 300.0}));
  EXPECT_EQ(m.values().size(), static_cast<size_t>(kNx * kNy * kNalt * kNh * kNw));
}

TEST(CostMap, LookupFindsTheRightCell) {
  const sorts::CostMap m = sorts::CostMap::from_bytes(fixture_bytes(), "fixture");
  // Cell (ix 3, iy 2): x in [100, 200), y in [100, 200); band 1: 480..680 m MSL;
  // heading 91 deg -> sector 2 (centred on 90); wind_x < 0 -> slice 0.
  EXPECT_DOUBLE_EQ(m.lookup(150.0, 150.0, 600.0, 91.0 * kPi / 180.0, -3.0), value_at(0, 2, 1, 2, 3) / 255.0);
  // Lower-left cell, lowest band, heading just below +x wraps to sector 0, wind_x >= 0 -> slice 1.
  EXPECT_DOUBLE_EQ(m.lookup(-200.0, -100.0, 380.0, -0.1, 0.0), value_at(1, 0, 0, 0, 0) / 255.0);
  // Sector 5 spans [202.5, 247.5) deg; adding turns changes nothing.
  EXPECT_DOUBLE_EQ(m.lookup(0.0, 0.0, 400.0, 203.0 * kPi / 180.0 + 4 * kPi, 1.0), value_at(1, 5, 0, 1, 2) / 255.0);
  EXPECT_DOUBLE_EQ(m.lookup(0.0, 0.0, 400.0, -3.0 * kPi / 4.0, 1.0), value_at(1, 5, 0, 1, 2) / 255.0);
}

TEST(CostMap, OutsideAndNaNGiveZero) {
  const sorts::CostMap m = sorts::CostMap::from_bytes(fixture_bytes(), "fixture");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.lookup(200.0, 0.0, 400.0, 0.0, 1.0), 0.0);    // x at the far edge
  EXPECT_EQ(m.lookup(-200.1, 0.0, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 200.0, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 0.0, 379.0, 0.0, 1.0), 0.0);      // below the lowest band
  EXPECT_EQ(m.lookup(0.0, 0.0, 680.0, 0.0, 1.0), 0.0);      // top edge is outside
  EXPECT_EQ(m.lookup(nan, 0.0, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, nan, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 0.0, nan, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 0.0, 400.0, nan, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 0.0, 400.0, inf, 1.0), 0.0);
  EXPECT_EQ(m.lookup(0.0, 0.0, 400.0, 0.0, nan), 0.0);
  EXPECT_EQ(m.lookup(inf, 0.0, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.lookup(1e300, -1e300, 400.0, 0.0, 1.0), 0.0);
  EXPECT_EQ(m.cell_index(nan, 0.0, 400.0, 0.0, 1.0), -1);
}

TEST(CostMap, MalformedFilesNameFileAndOffset) {
  const std::vector<uint8_t> good = fixture_bytes();
  EXPECT_NE(error_of({}).find("bad.bin: byte 0: file too short"), std::string::npos);
  std::vector<uint8_t> b = good;
  b[0] = 'X';
  EXPECT_NE(error_of(b).find("bad.bin: byte 0: not a cost-map file"), std::string::npos);
  b = good;
  b[8] = 3;
  EXPECT_NE(error_of(b).find("byte 8: unsupported cost-map version 3"), std::string::npos);
  b = good;
  b[12] = 0;  // nx = 0
  EXPECT_NE(error_of(b).find("byte 12: nx = 0 out of range"), std::string::npos);
  b = good;
  b[28] = 3;  // n_wind = 3
  EXPECT_NE(error_of(b).find("byte 28: n_wind must be 1 or 2"), std::string::npos);
  b = good;
  b.pop_back();
  EXPECT_NE(error_of(b).find("header says"), std::string::npos);
  b = good;
  std::memset(b.data() + 32, 0, 8);  // cell size 0
  EXPECT_NE(error_of(b).find("byte 32: cell size must be positive"), std::string::npos);
  b = good;
  std::memcpy(b.data() + 80, b.data() + 72, 8);  // second edge = first edge
  EXPECT_NE(error_of(b).find("byte 80: altitude band edges"), std::string::npos);
  EXPECT_THROW(sorts::CostMap::load("/nonexistent/cost_map.bin"), std::runtime_error);
}

// Version 2 (what `sorts costmap build` writes): the same values, zlib-compressed.
TEST(CostMap, CompressedFileHoldsTheSameValues) {
  const std::vector<uint8_t> raw = fixture_bytes();
  const size_t header = sorts::CostMap::kFixedHeaderBytes + 8 * (kNalt + 1);
  std::vector<uint8_t> packed(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(header));
  packed[8] = 2;
  uLongf size = compressBound(static_cast<uLong>(raw.size() - header));
  std::vector<uint8_t> z(size);
  ASSERT_EQ(compress(z.data(), &size, raw.data() + header, static_cast<uLong>(raw.size() - header)), Z_OK);
  packed.insert(packed.end(), z.begin(), z.begin() + static_cast<std::ptrdiff_t>(size));
  const sorts::CostMap a = sorts::CostMap::from_bytes(raw, "raw");
  const sorts::CostMap b = sorts::CostMap::from_bytes(packed, "packed");
  EXPECT_EQ(a.values(), b.values());
  std::vector<uint8_t> broken = packed;
  broken.resize(broken.size() - 3);
  EXPECT_NE(error_of(broken).find("do not inflate"), std::string::npos);
}

// The committed default map (config/cost_map.bin, `make artefacts`).
TEST(CostMap, DefaultMapLoadsAndShowsTheRunway26Final) {
  const sorts::CostMap m = sorts::CostMap::load(std::string(SORTS_SOURCE_DIR) + "/config/cost_map.bin");
  EXPECT_EQ(m.nx(), 240);
  EXPECT_EQ(m.num_heading_sectors(), 8);
  // Short final of 26 (east of x = 1470 m, heading west, wind_x >= 0), ~100 m AGL.
  EXPECT_GT(m.lookup(2300.0, 0.0, m.field_elevation() + 100.0, kPi, 1.0), 0.3);
  // Eastbound there only the odd runway-08 departure in a calm (wind_x >= 0 by a hair) climbs out.
  EXPECT_LT(m.lookup(2300.0, 0.0, m.field_elevation() + 100.0, 0.0, 1.0),
            0.25 * m.lookup(2300.0, 0.0, m.field_elevation() + 100.0, kPi, 1.0));
}

// The slice of the runway in use holds that runway's final: the planner
// picks it by runway, so in calm air a runway-08 arrival still values 08's
// traffic, which a wind-sign slice (calm: wind_x = 0 -> +1) would not.
TEST(CostMap, EachRunwaysSliceHoldsItsOwnFinal) {
  const sorts::CostMap m = sorts::CostMap::load(std::string(SORTS_SOURCE_DIR) + "/config/cost_map.bin");
  const sorts::Airport airport = sorts::load_airport(std::string(SORTS_SOURCE_DIR) + "/config/airport.yaml");
  const sorts::Runway& r08 = airport.runways.at(static_cast<size_t>(airport.runway_index("08")));
  const sorts::Runway& r26 = airport.runways.at(static_cast<size_t>(airport.runway_index("26")));
  EXPECT_EQ(sorts::wind_sign_for_runway(r08), -1);
  EXPECT_EQ(sorts::wind_sign_for_runway(r26), +1);
  const double z = m.field_elevation() + 150.0;
  // 2 km out on each final, flying the landing heading.
  const Eigen::Vector2d on08 = r08.threshold - 2000.0 * r08.direction();
  const Eigen::Vector2d on26 = r26.threshold - 2000.0 * r26.direction();
  const double final08 = m.lookup(on08.x(), on08.y(), z, r08.landing_heading, sorts::wind_sign_for_runway(r08));
  const double final26 = m.lookup(on26.x(), on26.y(), z, r26.landing_heading, sorts::wind_sign_for_runway(r26));
  EXPECT_GT(final08, 0.3);
  EXPECT_GT(final26, 0.3);
  // ... and the other runway's slice barely knows that final.
  EXPECT_LT(m.lookup(on08.x(), on08.y(), z, r08.landing_heading, sorts::wind_sign_for_runway(r26)), 0.25 * final08);
  EXPECT_LT(m.lookup(on26.x(), on26.y(), z, r26.landing_heading, sorts::wind_sign_for_runway(r08)), 0.25 * final26);
}
