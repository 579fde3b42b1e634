"""The user study: its records, a synthetic study, and its statistics.

* ``records``    trials.csv, one row per participant x trial (the
  questionnaire's ten ratings and the objective measures), append-only
* ``synthetic``  a study folder with known effects, for tests and demos
* ``analysis``   the paper's analysis with pingouin: repeated-measures
  correlations, navigation and safety scores, repeated-measures ANOVA with
  post-hoc tests, box plots

Imports: the package face (and pandas, pingouin, matplotlib).
"""
