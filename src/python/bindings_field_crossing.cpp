// sorts._core, continued: where the planner's arrival may cross the field
// (sorts/field_crossing.h), so that a test can hold the report's "crossed
// field low" (sorts.experiments.pattern_conformance) to the same geometry.
// Called from bindings.cpp.
#include <pybind11/pybind11.h>

#include "sorts/airport.h"
#include "sorts/field_crossing.h"

namespace py = pybind11;

namespace sorts {

void bind_field_crossing(py::module_& m) {
  m.def("crosses_field_low",
        [](const Airport& a, int runway, double min_height, double margin, double x0, double y0, double z0, double x1,
           double y1, double z1) {
          FieldCrossing c;
          c.min_height = min_height;
          c.margin = margin;
          return crosses_field_low(a, runway, c, x0, y0, z0, x1, y1, z1);
        },
        py::arg("airport"), py::arg("runway"), py::arg("min_height"), py::arg("margin"), py::arg("x0"), py::arg("y0"),
        py::arg("z0"), py::arg("x1"), py::arg("y1"), py::arg("z1"),
        "Does the step (x0, y0, z0) -> (x1, y1, z1) (map frame, z MSL) cross runway index `runway`'s field "
        "(from `margin` before its threshold to `margin` past its far end) at more than 45 deg to its axis, "
        "lower than `min_height` above pattern altitude? False when min_height <= 0. IndexError for a bad runway.");
}

}  // namespace sorts
