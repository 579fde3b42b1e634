"""Shared by the planner rostest nodes: record messages from callbacks under
one lock, and wait (in wall time) until a condition on them holds."""
import threading
import time

import rospy


class Recording:
    """Mixin for unittest.TestCase classes; call init_recording() in setUpClass."""

    @classmethod
    def init_recording(cls):
        cls.lock = threading.Lock()

    @classmethod
    def on(cls, store):
        """A callback appending each message to `store`."""
        def cb(msg):
            with cls.lock:
                store.append(msg)
        return cb

    def wait_for(self, what, predicate, timeout=150.0):
        """Until predicate() (called under the lock) holds, or fail."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.1)
        self.fail("timed out waiting for " + what)

    def fallbacks_steady(self, since, decisions=3):
        """For wait_for: the last `decisions` telemetry messages after index
        `since` of self.telemetry have the same intent fallback count, so each
        of them was answered by the intent service."""
        later = self.telemetry[since:]
        return len(later) >= decisions and all(t.intent_fallbacks == later[-1].intent_fallbacks and t.intent_calls > 0
                                               for t in later[-decisions:])
