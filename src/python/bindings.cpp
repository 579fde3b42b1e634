// sorts._core: the C++ core seen from Python, so Python code (simulator,
// intent model, data tools) uses the very same primitive kinematics and
// airport geometry as the planner. Kept thin: no logic lives here.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "sorts/airport.h"
#include "sorts/config_yaml.h"
#include "sorts/primitive_library.h"

namespace py = pybind11;
using sorts::Airport;

namespace sorts {
void bind_maps(py::module_& m);     // reference paths and cost map: bindings_maps.cpp
void bind_landing(py::module_& m);  // the stabilised-approach landing: bindings_landing.cpp
void bind_departure(py::module_& m);  // when a departure has left: bindings_departure.cpp
void bind_field_crossing(py::module_& m);  // where an arrival may cross the field: bindings_field_crossing.cpp
}  // namespace sorts
using sorts::PrimitiveLibrary;

namespace {

sorts::Pose make_pose(double x, double y, double z, double heading) {
  sorts::Pose pose;
  pose.position = Eigen::Vector3d(x, y, z);
  pose.heading = heading;
  return pose;
}

// N x 3 x S array of trajectories, the layout Python code indexes naturally.
py::array_t<double> stack(const sorts::SuccessorTrajectories::Rows& x,
                          const sorts::SuccessorTrajectories::Rows& y,
                          const sorts::SuccessorTrajectories::Rows& z) {
  const py::ssize_t n = x.rows(), s = x.cols();
  py::array_t<double> out({n, py::ssize_t{3}, s});
  auto view = out.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (py::ssize_t k = 0; k < s; ++k) {
      view(i, 0, k) = x(i, k);
      view(i, 1, k) = y(i, k);
      view(i, 2, k) = z(i, k);
    }
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "SoRTS C++ core: motion primitives and the airport model";

  py::class_<sorts::PrimitiveLibraryConfig>(m, "PrimitiveLibraryConfig")
      .def(py::init<>())
      .def_readwrite("airspeeds", &sorts::PrimitiveLibraryConfig::airspeeds)
      .def_readwrite("banks", &sorts::PrimitiveLibraryConfig::banks)
      .def_readwrite("vertical_rates", &sorts::PrimitiveLibraryConfig::vertical_rates)
      .def_readwrite("duration", &sorts::PrimitiveLibraryConfig::duration)
      .def_readwrite("samples", &sorts::PrimitiveLibraryConfig::samples)
      .def_readwrite("gravity", &sorts::PrimitiveLibraryConfig::gravity);

  py::class_<sorts::PrimitiveSpec>(m, "PrimitiveSpec")
      .def_readonly("airspeed", &sorts::PrimitiveSpec::airspeed)
      .def_readonly("bank", &sorts::PrimitiveSpec::bank)
      .def_readonly("vertical_rate", &sorts::PrimitiveSpec::vertical_rate)
      .def_readonly("yaw_rate", &sorts::PrimitiveSpec::yaw_rate)
      .def_readonly("airspeed_index", &sorts::PrimitiveSpec::airspeed_index)
      .def_readonly("bank_index", &sorts::PrimitiveSpec::bank_index)
      .def_readonly("vertical_rate_index", &sorts::PrimitiveSpec::vertical_rate_index);

  py::class_<PrimitiveLibrary>(m, "PrimitiveLibrary")
      .def(py::init<const sorts::PrimitiveLibraryConfig&>())
      .def_property_readonly("size", &PrimitiveLibrary::size)
      .def_property_readonly("samples", &PrimitiveLibrary::samples)
      .def_property_readonly("duration", &PrimitiveLibrary::duration)
      .def_property_readonly("config", &PrimitiveLibrary::config)
      .def("spec", &PrimitiveLibrary::spec, py::arg("id"))
      .def("id", &PrimitiveLibrary::id, py::arg("airspeed_index"), py::arg("bank_index"),
           py::arg("vertical_rate_index"))
      .def("sample_times", [](const PrimitiveLibrary& lib) {
        Eigen::VectorXd t(lib.samples());
        for (int k = 0; k < lib.samples(); ++k) t(k) = lib.sample_time(k);
        return t;
      })
      .def("body_trajectories",
           [](const PrimitiveLibrary& lib) { return stack(lib.body_x(), lib.body_y(), lib.body_z()); },
           "All primitives in the body frame, shape (size, 3, samples) [m].")
      .def("place",
           [](const PrimitiveLibrary& lib, int id, double x, double y, double z, double heading) {
             return Eigen::MatrixXd(lib.place(id, make_pose(x, y, z, heading)));
           },
           py::arg("id"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"),
           "One primitive flown from a pose, shape (3, samples), map frame [m].")
      .def("end_pose",
           [](const PrimitiveLibrary& lib, int id, double x, double y, double z, double heading) {
             const sorts::Pose end = lib.end_pose(id, make_pose(x, y, z, heading));
             return py::make_tuple(end.position.x(), end.position.y(), end.position.z(), end.heading);
           },
           py::arg("id"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"),
           "(x, y, z, heading) at the end of the primitive.")
      .def("place_all",
           [](const PrimitiveLibrary& lib, double x, double y, double z, double heading) {
             sorts::SuccessorTrajectories out;
             lib.place_all(make_pose(x, y, z, heading), out);
             return py::make_tuple(stack(out.x, out.y, out.z), Eigen::VectorXd(out.end_heading.matrix()));
           },
           py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"),
           "Every primitive from one pose: ((size, 3, samples) positions, (size,) end headings).");

  py::class_<sorts::GoalRegion>(m, "GoalRegion")
      .def_readonly("along_min", &sorts::GoalRegion::along_min)
      .def_readonly("along_max", &sorts::GoalRegion::along_max)
      .def_readonly("cross_max", &sorts::GoalRegion::cross_max)
      .def_readonly("agl_min", &sorts::GoalRegion::agl_min)
      .def_readonly("agl_max", &sorts::GoalRegion::agl_max)
      .def_readonly("heading_tolerance", &sorts::GoalRegion::heading_tolerance);

  py::class_<sorts::PatternGeometry>(m, "PatternGeometry")
      .def_readonly("downwind_offset", &sorts::PatternGeometry::downwind_offset)
      .def_readonly("base_extension", &sorts::PatternGeometry::base_extension)
      .def_readonly("min_final", &sorts::PatternGeometry::min_final)
      .def_readonly("entry_leg", &sorts::PatternGeometry::entry_leg);

  py::class_<sorts::Runway>(m, "Runway")
      .def_readonly("name", &sorts::Runway::name)
      .def_readonly("threshold", &sorts::Runway::threshold)
      .def_readonly("landing_heading", &sorts::Runway::landing_heading)
      .def_readonly("length", &sorts::Runway::length)
      .def_readonly("pattern_side", &sorts::Runway::pattern_side)
      .def("direction", &sorts::Runway::direction)
      .def("pattern_normal", &sorts::Runway::pattern_normal)
      .def("departure_end", &sorts::Runway::departure_end)
      .def("headwind", [](const sorts::Runway& r, double wx, double wy) { return r.headwind({wx, wy}); },
           py::arg("wind_x"), py::arg("wind_y"));

  py::class_<sorts::PatternLegs>(m, "PatternLegs")
      .def_readonly("entry_start", &sorts::PatternLegs::entry_start)
      .def_readonly("downwind_entry", &sorts::PatternLegs::downwind_entry)
      .def_readonly("crosswind_end", &sorts::PatternLegs::crosswind_end)
      .def_readonly("base_start", &sorts::PatternLegs::base_start)
      .def_readonly("final_start", &sorts::PatternLegs::final_start)
      .def_readonly("threshold", &sorts::PatternLegs::threshold);

  py::class_<sorts::EntryDirection>(m, "EntryDirection")
      .def_readonly("name", &sorts::EntryDirection::name)
      .def_readonly("bearing", &sorts::EntryDirection::bearing);

  py::class_<sorts::RunwayUse>(m, "RunwayUse")
      .def_readonly("occupancy", &sorts::RunwayUse::occupancy)
      .def_readonly("exit_speed", &sorts::RunwayUse::exit_speed)
      .def_readonly("strip_half_width", &sorts::RunwayUse::strip_half_width)
      .def_readonly("calm_wind", &sorts::RunwayUse::calm_wind);

  py::class_<Airport>(m, "Airport")
      .def_readonly("name", &Airport::name)
      .def_readonly("frame_id", &Airport::frame_id)
      .def_readonly("field_elevation", &Airport::field_elevation)
      .def_readonly("pattern_altitude_agl", &Airport::pattern_altitude_agl)
      .def_readonly("reference_point", &Airport::reference_point)
      .def_readonly("spawn_ring_radius", &Airport::spawn_ring_radius)
      .def_readonly("boundary_radius", &Airport::boundary_radius)
      .def_readonly("pattern", &Airport::pattern)
      .def_readonly("goal", &Airport::goal)
      .def_readonly("landing", &Airport::landing)
      .def_readonly("runway_use", &Airport::runway_use)
      .def_readonly("departure", &Airport::departure)
      .def_readonly("runways", &Airport::runways)
      .def_readonly("entry_directions", &Airport::entry_directions)
      .def("pattern_altitude_msl", &Airport::pattern_altitude_msl)
      .def("runway_index", &Airport::runway_index, py::arg("name"))
      .def("entry_index", &Airport::entry_index, py::arg("name"))
      .def("runway_in_use",
           [](const Airport& a, double wx, double wy, int calm_runway) {
             return a.runway_in_use({wx, wy}, calm_runway);
           },
           py::arg("wind_x"), py::arg("wind_y"), py::arg("calm_runway"))
      .def("in_goal",
           [](const Airport& a, int runway, double x, double y, double z, double heading) {
             return a.in_goal(runway, Eigen::Vector3d(x, y, z), heading);
           },
           py::arg("runway"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"))
      .def("outside_boundary",
           [](const Airport& a, double x, double y, double z) {
             return a.outside_boundary(Eigen::Vector3d(x, y, z));
           },
           py::arg("x"), py::arg("y"), py::arg("z"))
      .def("on_runway",
           [](const Airport& a, int runway, double x, double y) { return a.on_runway(runway, Eigen::Vector2d(x, y)); },
           py::arg("runway"), py::arg("x"), py::arg("y"))
      .def("same_strip", &Airport::same_strip, py::arg("a"), py::arg("b"))
      .def("spawn_point", &Airport::spawn_point, py::arg("bearing"))
      .def("pattern_legs", &Airport::pattern_legs, py::arg("runway"));

  m.def("load_airport", &sorts::load_airport, py::arg("path"));
  m.def("airport_from_yaml", &sorts::airport_from_yaml, py::arg("text"), py::arg("source"));
  m.def("load_primitive_config", &sorts::load_primitive_config, py::arg("path"));
  m.def("primitive_config_from_yaml", &sorts::primitive_config_from_yaml, py::arg("text"),
        py::arg("source"));

  sorts::bind_landing(m);  // the stabilised-approach landing
  sorts::bind_departure(m);  // when a departure has left (registers DepartureCriteria)
  sorts::bind_field_crossing(m);  // where an arrival may cross the field
  sorts::bind_maps(m);  // reference paths, cost map
}
