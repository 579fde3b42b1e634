// sorts._core, continued: reference paths and the cost map, so that Python
// tools and tests use (and check) the very loaders and distance functions the
// planner uses. Kept in its own file, called from bindings.cpp.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "sorts/cost_map.h"
#include "sorts/reference_path.h"
#include "buffers.h"

namespace py = pybind11;

namespace sorts {

void bind_maps(py::module_& m) {
  py::enum_<PathKind>(m, "PathKind")
      .value("arrival", PathKind::kArrival)
      .value("departure", PathKind::kDeparture);

  py::class_<PathProjection>(m, "PathProjection")
      .def_readonly("distance", &PathProjection::distance)
      .def_readonly("arc_length", &PathProjection::arc_length)
      .def_readonly("segment", &PathProjection::segment);

  py::class_<ReferencePath>(m, "ReferencePath")
      .def_readonly("kind", &ReferencePath::kind)
      .def_readonly("runway", &ReferencePath::runway)
      .def_readonly("direction", &ReferencePath::direction)
      .def_readonly("points", &ReferencePath::points, "3 x M points, map frame [m]")
      .def_readonly("arc_length", &ReferencePath::arc_length)
      .def_property_readonly("length", &ReferencePath::length)
      .def("__len__", &ReferencePath::size)
      .def("at", &ReferencePath::at, py::arg("s"))
      .def("closest_point",
           [](const ReferencePath& p, double x, double y, double z) {
             return closest_point(p, Eigen::Vector3d(x, y, z));
           },
           py::arg("x"), py::arg("y"), py::arg("z"))
      .def("distance",
           [](const ReferencePath& p, double x, double y, double z) {
             return distance_to_path(p, Eigen::Vector3d(x, y, z));
           },
           py::arg("x"), py::arg("y"), py::arg("z"))
      .def("mean_closest_distance",
           [](const ReferencePath& p, const py::buffer& traj) { return mean_closest_distance(p, trajectory_from(traj)); },
           py::arg("trajectory"), "mean closest-point distance of a (3, N) trajectory [m]")
      .def("mean_aligned_distance",
           [](const ReferencePath& p, const py::buffer& traj) { return mean_aligned_distance(p, trajectory_from(traj)); },
           py::arg("trajectory"), "mean distance of a (3, N) trajectory to the path walked in step [m]");

  py::class_<ReferencePathSet>(m, "ReferencePathSet")
      .def_static("load", &ReferencePathSet::load, py::arg("path"), py::arg("airport"))
      .def_static("parse", &ReferencePathSet::parse, py::arg("text"), py::arg("source"), py::arg("airport"))
      .def("index", &ReferencePathSet::index, py::arg("kind"), py::arg("runway"), py::arg("direction"))
      .def("path", &ReferencePathSet::path, py::arg("index"), py::return_value_policy::reference_internal)
      .def("find",
           [](const ReferencePathSet& s, PathKind k, int r, int d) -> const ReferencePath* { return s.find(k, r, d); },
           py::arg("kind"), py::arg("runway"), py::arg("direction"), py::return_value_policy::reference_internal,
           "the path, or None")
      .def("__len__", &ReferencePathSet::size)
      .def_property_readonly("paths", &ReferencePathSet::paths);

  m.def("wind_sign_for_runway", &sorts::wind_sign_for_runway, py::arg("runway"),
        "The cost map's wind slice (+1 / -1) that holds the traffic of this runway in use.");

  py::class_<CostMap>(m, "CostMap")
      .def_static("load", &CostMap::load, py::arg("path"))
      .def_static("from_bytes",
                  [](py::bytes data, const std::string& source) {
                    const std::string s = data;
                    return CostMap::from_bytes(std::vector<uint8_t>(s.begin(), s.end()), source);
                  },
                  py::arg("data"), py::arg("source"))
      .def("lookup", &CostMap::lookup, py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"),
           py::arg("wind_sign"))
      .def("lookup_many",
           [](const CostMap& c, const py::buffer& x, const py::buffer& y, const py::buffer& z,
              const py::buffer& heading, const py::buffer& wind) {
             const py::buffer_info ix = float64_buffer(x, 1, "x"), iy = float64_buffer(y, 1, "y"),
                                   iz = float64_buffer(z, 1, "z"), ih = float64_buffer(heading, 1, "heading"),
                                   iw = float64_buffer(wind, 1, "wind_sign");
             const Column cx = column_from(ix), cy = column_from(iy), cz = column_from(iz), ch = column_from(ih),
                          cw = column_from(iw);
             const py::ssize_t n = cx.size;
             if (cy.size != n || cz.size != n || ch.size != n || cw.size != n)
               throw py::value_error("lookup_many: arrays must have the same length");
             Eigen::VectorXd out(n);
             for (py::ssize_t i = 0; i < n; ++i) out(i) = c.lookup(cx[i], cy[i], cz[i], ch[i], cw[i]);
             return out;
           },
           py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"), py::arg("wind_sign"),
           "lookup over 1-D arrays of equal length")
      .def("cell_index", &CostMap::cell_index, py::arg("x"), py::arg("y"), py::arg("z"), py::arg("heading"),
           py::arg("wind_sign"))
      .def_property_readonly("nx", &CostMap::nx)
      .def_property_readonly("ny", &CostMap::ny)
      .def_property_readonly("num_altitude_bands", &CostMap::num_altitude_bands)
      .def_property_readonly("num_heading_sectors", &CostMap::num_heading_sectors)
      .def_property_readonly("num_wind_signs", &CostMap::num_wind_signs)
      .def_property_readonly("cell_size", &CostMap::cell_size)
      .def_property_readonly("origin_x", &CostMap::origin_x)
      .def_property_readonly("origin_y", &CostMap::origin_y)
      .def_property_readonly("field_elevation", &CostMap::field_elevation)
      .def_property_readonly("clip_count", &CostMap::clip_count)
      .def_property_readonly("band_edges_agl", &CostMap::band_edges_agl);
}

}  // namespace sorts
