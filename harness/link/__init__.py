"""The MAVLink 2 ground link between the ground station (planner) and the aircraft.

Real pymavlink bytes in both directions, an in-process transport in simulated time with seeded
impairments, a .tlog of every byte the ground sent and received, an optional live UDP mirror for a real
ground station, and MAVLink 2 signing. See :class:`MavLinkNetwork`.

The messages are encoded with this package's own generated dialect (common.xml + HARNESS_PLAN_CHUNK,
wire protocol 2.0), so they are MAVLink 2 whatever mode pymavlink's mavutil was first imported in.
MAVLINK20 is still set for any mavutil use that follows (it must be set before mavutil is imported).
"""
import os

os.environ["MAVLINK20"] = "1"

from .network import G2V, V2G, MavLinkNetwork, load_signing_key  # noqa: E402
from .transport import ChannelImpairments, Delivery, InProcessTransport, LinkModel, Transport  # noqa: E402

__all__ = ["MavLinkNetwork", "Transport", "InProcessTransport", "LinkModel", "ChannelImpairments", "Delivery",
           "load_signing_key", "V2G", "G2V"]
