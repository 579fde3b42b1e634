"""The user study: its protocol and sessions, records, a synthetic study, and its statistics.

* ``protocol``      the six scenarios, the order of second pilots, a trial's scenario
* ``session_node``  the user_study node: one participant's session in the simulator
* ``questionnaire`` the ten statements asked at a terminal, and the rating
  model of a pilot-model participant
* ``batch``         a study of pilot-model participants, session by session (roslaunch jobs)
* ``records``       trials.csv, one row per participant x trial (the
  questionnaire's ten ratings and the objective measures), append-only
* ``synthetic``     a study folder with known effects, for tests and demos
* ``analysis``      the paper's analysis with pingouin: repeated-measures
  correlations, navigation and safety scores, repeated-measures ANOVA with
  post-hoc tests, box plots

Imports: ``sorts.experiments`` (episodes and their measures), ``sorts.pilot``,
``sorts.viz``, ``sorts.sim``, ``sorts.maps``, ``sorts.traffic``, the package face (and pandas,
pingouin, matplotlib); only ``sorts.commands`` imports it.
"""
