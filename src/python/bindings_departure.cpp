// sorts._core, continued: when a departure has left (sorts/departure.h), so
// that the judge and the reports decide departures with the planner's code.
// Called from bindings.cpp.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "sorts/airport.h"
#include "sorts/departure.h"

namespace py = pybind11;

namespace sorts {

void bind_departure(py::module_& m) {
  py::class_<DepartureCriteria>(m, "DepartureCriteria")
      .def_readonly("exit_radius", &DepartureCriteria::exit_radius)
      .def_readonly("sector_half_width", &DepartureCriteria::sector_half_width)
      .def_readonly("min_height", &DepartureCriteria::min_height);

  m.def("departure_crossing",
        [](const Airport& a, int exit, double x0, double y0, double z0, double x1, double y1, double z1) {
          return static_cast<int>(departure_crossing(a, exit, Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)));
        },
        py::arg("airport"), py::arg("exit"), py::arg("x0"), py::arg("y0"), py::arg("z0"), py::arg("x1"),
        py::arg("y1"), py::arg("z1"),
        "Does the segment (x0, y0, z0) -> (x1, y1, z1) (map frame, z MSL) cross the exit ring outward? "
        "0: no (kNone), 1: it left through exit's sector high enough (kExit), 2: outside the sector "
        "(kWrongSector), 3: below min_height (kTooLow); exit -1 accepts any sector. IndexError for a bad exit.");
}

}  // namespace sorts
