"""The guidance artefacts: the world the planner searches in.

* ``airport``         the airport model (config/airport.yaml, parsed by the C++ core)
* ``landing``         the stabilised-approach landing of the planner and the judge (C++ core)
* ``primitives``      the motion-primitive library and its published text format
* ``reference_paths`` the paper's tau_R, built from traffic tracks
* ``cost_map``        the paper's v(s), the traffic cost map built from traffic tracks

Imports: ``sorts.traffic`` (the tracks the artefacts are built from) and the
package face. Drawing them lives in ``sorts.viz.plots``.
"""
