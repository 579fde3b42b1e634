"""The social module: p_theta, a learned intent model over the motion primitives.

* ``goals``      IntentNode goal codes from track labels and file names
* ``frames``     the ego-centred, heading-aligned frame and history padding
* ``features``   raw histories -> model inputs (the same code for training and serving)
* ``windows``    training / evaluation windows cut from TrajAir scenes and CSV tracks
* ``model``      the socially-aware goal-conditioned CVAE (SocialIntentCVAE)
* ``predictors`` the predictor interface, the learned model and constant velocity
* ``config``     the training configuration (config/intent_model.yaml)
* ``train``      seeded, resumable training with early stopping
* ``evaluate``   minADE_K / minFDE_K of a predictor against constant velocity
* ``action_probs`` predicted futures -> a distribution over the 252 primitives
* ``service``    the /intent/query request handling (rospy kept at the edge)
* ``bench``      calls per second through the real ROS service

Imports: ``sorts.maps``, ``sorts.traffic``, the package face, and the generated
ROS interfaces in the service node and its bench; never ``sorts.sim``.
"""
