#include "sorts/config_yaml.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "yaml_document.h"

#include "sorts/units.h"

namespace sorts {
namespace {

class Reader {
 public:
  Reader(std::string source, std::string prefix) : source_(std::move(source)), prefix_(std::move(prefix)) {}

  YAML::Node child(const YAML::Node& node, const std::string& key) const {
    const YAML::Node value = node[key];
    if (!value) throw error(key, "is missing");
    return value;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    const YAML::Node value = child(node, key);
    double x;
    try {
      x = value.as<double>();
    } catch (const YAML::Exception&) {
      throw error(key, "is not a number");
    }
    if (!std::isfinite(x)) throw error(key, "is not finite");
    return x;
  }

  double number_or(const YAML::Node& node, const std::string& key, double fallback) const {
    return node[key] ? number(node, key) : fallback;
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    try {
      return child(node, key).as<std::string>();
    } catch (const YAML::Exception&) {
      throw error(key, "is not a string");
    }
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key) const {
    const YAML::Node list = child(node, key);
    if (!list.IsSequence()) throw error(key, "is not a list");
    std::vector<double> out;
    for (size_t i = 0; i < list.size(); ++i) {
      double x;
      try {
        x = list[i].as<double>();
      } catch (const YAML::Exception&) {
        throw error(key + "[" + std::to_string(i) + "]", "is not a number");
      }
      if (!std::isfinite(x)) throw error(key + "[" + std::to_string(i) + "]", "is not finite");
      out.push_back(x);
    }
    return out;
  }

  Eigen::Vector2d point(const YAML::Node& node, const std::string& key) const {
    const std::vector<double> xy = numbers(node, key);
    if (xy.size() != 2) throw error(key, "must be [x, y]");
    return {xy[0], xy[1]};
  }

  std::runtime_error error(const std::string& key, const std::string& what) const {
    return std::runtime_error(source_ + ": " + prefix_ + key + " " + what);
  }

 private:
  std::string source_;
  std::string prefix_;
};

}  // namespace

Airport airport_from_yaml(const std::string& text, const std::string& source) {
  const YAML::Node a = detail::yaml_section(text, source, "airport");
  const Reader r(source, "airport.");
  Airport airport;
  airport.name = a["name"] ? r.text(a, "name") : "airport";
  airport.frame_id = a["frame_id"] ? r.text(a, "frame_id") : "map";
  airport.field_elevation = r.number(a, "field_elevation_m");
  airport.pattern_altitude_agl = r.number(a, "pattern_altitude_agl_m");
  airport.reference_point = r.point(a, "reference_point_m");
  airport.spawn_ring_radius = r.number(a, "spawn_ring_radius_m");
  airport.boundary_radius = r.number(a, "boundary_radius_m");
  if (airport.spawn_ring_radius <= 0.0 || airport.boundary_radius <= airport.spawn_ring_radius) {
    throw r.error("boundary_radius_m", "must exceed spawn_ring_radius_m > 0");
  }

  const YAML::Node p = r.child(a, "pattern");
  const Reader rp(source, "airport.pattern.");
  airport.pattern.downwind_offset = rp.number(p, "downwind_offset_m");
  airport.pattern.base_extension = rp.number(p, "base_extension_m");
  airport.pattern.min_final = rp.number(p, "min_final_m");
  airport.pattern.entry_leg = rp.number(p, "entry_leg_m");
  if (airport.pattern.base_extension < airport.pattern.min_final) {
    throw rp.error("base_extension_m", "is shorter than min_final_m");
  }

  const YAML::Node g = r.child(a, "goal");
  const Reader rg(source, "airport.goal.");
  airport.goal.along_min = rg.number(g, "along_min_m");
  airport.goal.along_max = rg.number(g, "along_max_m");
  airport.goal.cross_max = rg.number(g, "cross_max_m");
  airport.goal.agl_min = rg.number(g, "agl_min_m");
  airport.goal.agl_max = rg.number(g, "agl_max_m");
  airport.goal.heading_tolerance = units::deg(rg.number(g, "heading_tolerance_deg"));
  if (airport.goal.along_min >= airport.goal.along_max || airport.goal.agl_min >= airport.goal.agl_max) {
    throw rg.error("along_min_m", "and agl_min_m must be below their maxima");
  }

  const YAML::Node l = r.child(a, "landing");
  const Reader rl(source, "airport.landing.");
  LandingCriteria& landing = airport.landing;
  landing.min_established = rl.number(l, "min_established_m");
  landing.gate_along = rl.number(l, "gate_along_m");
  landing.final_max = rl.number(l, "final_max_m");
  landing.past_threshold_max = rl.number(l, "past_threshold_max_m");
  landing.cross_track = rl.number(l, "cross_track_m");
  landing.cross_track_per_m = rl.number(l, "cross_track_per_m");
  landing.course_tolerance = units::deg(rl.number(l, "course_tolerance_deg"));
  landing.glide_path = units::deg(rl.number(l, "glide_path_deg"));
  landing.above_glide_path = rl.number(l, "above_glide_path_m");
  landing.height_min = rl.number(l, "height_min_m");
  landing.max_climb = rl.number(l, "max_climb_mps");
  if (landing.min_established <= 0.0) throw rl.error("min_established_m", "must be positive");
  if (landing.final_max <= landing.gate_along + landing.min_established) {
    throw rl.error("final_max_m", "must exceed gate_along_m + min_established_m");
  }
  if (landing.past_threshold_max < 0.0 || -landing.gate_along > landing.past_threshold_max) {
    throw rl.error("past_threshold_max_m", "must be >= 0 and reach the gate");
  }
  if (landing.cross_track <= 0.0 || landing.cross_track_per_m < 0.0) {
    throw rl.error("cross_track_m", "must be positive (and cross_track_per_m >= 0)");
  }
  if (landing.course_tolerance <= 0.0 || landing.course_tolerance >= units::deg(90.0)) {
    throw rl.error("course_tolerance_deg", "must be in (0, 90)");
  }
  if (landing.glide_path <= 0.0 || landing.glide_path >= units::deg(15.0)) {
    throw rl.error("glide_path_deg", "must be in (0, 15)");
  }
  if (landing.above_glide_path <= landing.height_min) {
    throw rl.error("above_glide_path_m", "must exceed height_min_m");
  }

  const YAML::Node u = r.child(a, "runway_use");
  const Reader ru(source, "airport.runway_use.");
  airport.runway_use.occupancy = ru.number(u, "occupancy_s");
  airport.runway_use.exit_speed = ru.number(u, "exit_speed_mps");
  airport.runway_use.strip_half_width = ru.number(u, "strip_half_width_m");
  airport.runway_use.calm_wind = units::knots(ru.number(u, "calm_wind_kt"));
  if (airport.runway_use.occupancy <= 0.0) throw ru.error("occupancy_s", "must be positive");
  if (airport.runway_use.exit_speed <= 0.0) throw ru.error("exit_speed_mps", "must be positive");
  if (airport.runway_use.strip_half_width <= 0.0) throw ru.error("strip_half_width_m", "must be positive");
  if (airport.runway_use.calm_wind < 0.0) throw ru.error("calm_wind_kt", "must be >= 0");

  const YAML::Node dep = r.child(a, "departure");
  const Reader rd(source, "airport.departure.");
  DepartureCriteria& departure = airport.departure;
  departure.exit_radius = rd.number(dep, "exit_radius_m");
  departure.sector_half_width = units::deg(rd.number(dep, "sector_half_width_deg"));
  departure.min_height = rd.number(dep, "min_height_agl_m");
  if (departure.exit_radius <= 0.0 || departure.exit_radius >= airport.boundary_radius) {
    throw rd.error("exit_radius_m", "must be positive and below boundary_radius_m");
  }
  if (departure.sector_half_width <= 0.0 || departure.sector_half_width > units::deg(180.0)) {
    throw rd.error("sector_half_width_deg", "must be in (0, 180]");
  }
  if (departure.min_height <= 0.0) throw rd.error("min_height_agl_m", "must be positive");

  const YAML::Node runways = r.child(a, "runways");
  if (!runways.IsSequence() || runways.size() == 0) throw r.error("runways", "must be a non-empty list");
  for (size_t i = 0; i < runways.size(); ++i) {
    const Reader rr(source, "airport.runways[" + std::to_string(i) + "].");
    Runway rwy;
    rwy.name = rr.text(runways[i], "name");
    rwy.threshold = rr.point(runways[i], "threshold_m");
    rwy.landing_heading = units::wrap_angle(units::deg(rr.number(runways[i], "landing_heading_deg")));
    rwy.length = rr.number(runways[i], "length_m");
    const std::string traffic = rr.text(runways[i], "traffic");
    if (traffic != "left" && traffic != "right") throw rr.error("traffic", "must be 'left' or 'right'");
    rwy.pattern_side = traffic == "left" ? +1 : -1;
    airport.runways.push_back(rwy);
  }

  const YAML::Node entries = r.child(a, "entry_directions");
  if (!entries.IsSequence() || entries.size() == 0) {
    throw r.error("entry_directions", "must be a non-empty list");
  }
  for (size_t i = 0; i < entries.size(); ++i) {
    const Reader re(source, "airport.entry_directions[" + std::to_string(i) + "].");
    airport.entry_directions.push_back(
        EntryDirection{re.text(entries[i], "name"), units::wrap_angle(units::deg(re.number(entries[i], "bearing_deg")))});
  }
  return airport;
}

Airport load_airport(const std::string& path) { return airport_from_yaml(detail::read_text_file(path), path); }

PrimitiveLibraryConfig primitive_config_from_yaml(const std::string& text, const std::string& source) {
  const YAML::Node p = detail::yaml_section(text, source, "primitives");
  const Reader r(source, "primitives.");
  PrimitiveLibraryConfig config;
  for (double kt : r.numbers(p, "airspeeds_kt")) config.airspeeds.push_back(units::knots(kt));
  for (double deg : r.numbers(p, "bank_angles_deg")) config.banks.push_back(units::deg(deg));
  for (double fpm : r.numbers(p, "vertical_rates_fpm")) config.vertical_rates.push_back(units::fpm(fpm));
  config.duration = r.number(p, "duration_s");
  const double samples = r.number(p, "samples");
  if (samples != std::floor(samples) || samples < 2 || samples > 10000) {
    throw r.error("samples", "must be an integer from 2 to 10000");
  }
  config.samples = static_cast<int>(samples);
  config.gravity = r.number_or(p, "gravity_mps2", 9.81);
  return config;
}

PrimitiveLibraryConfig load_primitive_config(const std::string& path) {
  return primitive_config_from_yaml(detail::read_text_file(path), path);
}

}  // namespace sorts
