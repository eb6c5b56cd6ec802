"""The worlds a planner flies in, behind one :class:`harness.worlds.protocol.World` protocol.

``linear``: the planner's own model (exact ZOH double integrator plus a bounded disturbance).
``jsbsim``: JSBSim 6-DOF aircraft, the inner autopilot and (by default) the MAVLink link.
"""
