// sorts._core, continued: the stabilised-approach landing (sorts/landing.h),
// so that the judge and the reports decide landings with the planner's code.
// Called from bindings.cpp. Tracks are (3, N) float64 arrays, map frame [m].
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "buffers.h"
#include "sorts/airport.h"
#include "sorts/landing.h"

namespace sorts {

void bind_landing(py::module_& m) {
  py::class_<LandingCriteria>(m, "LandingCriteria")
      .def_readonly("min_established", &LandingCriteria::min_established)
      .def_readonly("gate_along", &LandingCriteria::gate_along)
      .def_readonly("final_max", &LandingCriteria::final_max)
      .def_readonly("past_threshold_max", &LandingCriteria::past_threshold_max)
      .def_readonly("cross_track", &LandingCriteria::cross_track)
      .def_readonly("cross_track_per_m", &LandingCriteria::cross_track_per_m)
      .def_readonly("course_tolerance", &LandingCriteria::course_tolerance)
      .def_readonly("glide_path", &LandingCriteria::glide_path)
      .def_readonly("above_glide_path", &LandingCriteria::above_glide_path)
      .def_readonly("height_min", &LandingCriteria::height_min)
      .def_readonly("max_climb", &LandingCriteria::max_climb);

  py::class_<FinalCoordinates>(m, "FinalCoordinates")
      .def_readonly("along", &FinalCoordinates::along)
      .def_readonly("cross", &FinalCoordinates::cross)
      .def_readonly("height", &FinalCoordinates::height)
      .def_readonly("course_error", &FinalCoordinates::course_error);

  py::class_<ApproachProgress>(m, "ApproachProgress")
      .def(py::init<>())
      .def_readonly("established_since", &ApproachProgress::established_since)
      .def_readonly("last_along", &ApproachProgress::last_along)
      .def_property_readonly("established", &ApproachProgress::established)
      .def_property_readonly("established_length", &ApproachProgress::established_length);

  m.def("final_coordinates",
        [](const Airport& a, int runway, double x, double y, double z, double course) {
          return final_coordinates(a, runway, Eigen::Vector3d(x, y, z), course);
        },
        py::arg("airport"), py::arg("runway"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("course"));
  m.def("established_on_final", &established_on_final, py::arg("airport"), py::arg("coordinates"),
        py::arg("vertical_rate"));
  m.def("advance_approach",
        [](const Airport& a, int runway, ApproachProgress& p, double x, double y, double z, double course,
           double vertical_rate) {
          return advance_approach(a, runway, p, Eigen::Vector3d(x, y, z), course, vertical_rate);
        },
        py::arg("airport"), py::arg("runway"), py::arg("progress"), py::arg("x"), py::arg("y"), py::arg("z"),
        py::arg("course"), py::arg("vertical_rate"),
        "Feeds one sample into `progress` (updated in place); True when it completes a landing.");
  m.def("first_landing",
        [](const Airport& a, int runway, const py::buffer& track, const py::buffer& course,
           const py::buffer& vertical_rate) {
          ApproachProgress p;
          const int k = first_landing(a, runway, trajectory_from(track), vector_from(course, "course"),
                                      vector_from(vertical_rate, "vertical_rate"), &p);
          return py::make_tuple(k, p);
        },
        py::arg("airport"), py::arg("runway"), py::arg("track"), py::arg("course"), py::arg("vertical_rate"),
        "(index of the sample completing the first landing or -1, ApproachProgress there).");
  m.def("track_course_and_climb",
        [](const py::buffer& track, double dt) {
          Eigen::VectorXd course, climb;
          track_course_and_climb(trajectory_from(track), dt, course, climb);
          return py::make_tuple(course, climb);
        },
        py::arg("track"), py::arg("dt") = 1.0, "(course [rad], rate of climb [m/s]) per sample.");
  m.def("continue_to_gate",
        [](const Airport& a, int runway, const py::buffer& track, double dt) {
          return continue_to_gate(a, runway, trajectory_from(track), dt);
        },
        py::arg("airport"), py::arg("runway"), py::arg("track"), py::arg("dt") = 1.0,
        "A recorded (3, N) track that ends short of the gate, continued to it (see sorts/landing.h).");
}

}  // namespace sorts
