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
