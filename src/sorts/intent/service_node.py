"""The rospy node around ``IntentService`` (scripts/intent_service).

Private rosparams:

    ~predictor    learned | constant_velocity | package.module:ClassName (default learned)
    ~checkpoint   the learned model's checkpoint (default: the package's config/intent_model.pt)
    ~threads      torch.set_num_threads (default 1: see launch/intent_service.launch)
    ~samples      predicted futures per node scored against the primitives (default 20)
    ~temperature  p_theta temperature [m] (default action_probs.DEFAULT_TEMPERATURE_M)
    ~seed         seed of the sampled futures, fixed per call (default 0)

The model is loaded once at start-up; a missing or corrupt checkpoint (or an
unknown predictor) stops the node with a fatal log line and exit status 1.
"""

import rospy
import torch

SERVICE_NAME = "/intent/query"     # the contract with the planner node


def main():
    rospy.init_node("intent_service")
    threads = int(rospy.get_param("~threads", 1))
    torch.set_num_threads(max(1, threads))

    from sorts.maps import primitives
    from sorts.intent import action_probs, predictors, service
    from sorts.srv import IntentQuery, IntentQueryResponse

    name = rospy.get_param("~predictor", "learned")
    options = {"checkpoint": rospy.get_param("~checkpoint", "") or None}
    try:
        predictor = predictors.make_predictor(name, options)
        server = service.IntentService(predictor, primitives.load_library(),
                                       samples=int(rospy.get_param("~samples", 20)),
                                       temperature=float(rospy.get_param("~temperature",
                                                                         action_probs.DEFAULT_TEMPERATURE_M)),
                                       seed=int(rospy.get_param("~seed", 0)))
    except (predictors.CheckpointError, ValueError, OSError, RuntimeError) as e:
        rospy.logfatal("intent_service: cannot start: %s", e)
        return 1

    def handle(req):
        try:
            ok, message, probs = server.handle(req.nodes)
        except Exception as e:  # never let one request take the service down
            ok, message, probs = False, "internal error: %s: %s" % (type(e).__name__, e), []
        if not ok:
            rospy.logwarn("intent_service: refused a request: %s", message)
        return IntentQueryResponse(ok=ok, message=message, num_primitives=server.num_primitives,
                                   probabilities=probs)

    rospy.Service(SERVICE_NAME, IntentQuery, handle)
    rospy.loginfo("intent_service: %s ready (predictor %s, t_obs %d, %d samples, %d threads)",
                  SERVICE_NAME, name, predictor.history_length, server.samples, threads)
    rospy.spin()
    return 0
