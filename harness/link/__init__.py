"""The MAVLink 2 ground link between the ground station (planner) and the aircraft.

Real pymavlink bytes in both directions, an in-process transport in simulated time with seeded
impairments, a .tlog of every byte the ground sent and received, an optional live UDP mirror for a real
ground station, and MAVLink 2 signing. See :class:`MavLinkNetwork`; :func:`validate_link_settings`
checks a scenario's link settings before anything runs.

The messages are encoded with this package's own generated dialect (common.xml + HARNESS_PLAN_CHUNK,
wire protocol 2.0), so they are MAVLink 2 whatever mode pymavlink's mavutil was first imported in.
MAVLINK20 is still set for any mavutil use that follows (it must be set before mavutil is imported).
pymavlink's own tools read the dialect once it is installed: ``python -m harness.link.dialect install``.
"""
import os

os.environ["MAVLINK20"] = "1"

from harness.link.network import MavLinkNetwork  # noqa: E402
from harness.link.settings import DEFAULT_GCS_SYSTEM_ID, load_signing_key, validate_link_settings  # noqa: E402
from harness.link.transport import (  # noqa: E402
                        G2V,
                        V2G,
                        Channel,
                        ChannelImpairments,
                        ChannelStats,
                        Delivery,
                        InProcessTransport,
                        LinkModel,
                        Transport,
)

__all__ = ["MavLinkNetwork", "Transport", "InProcessTransport", "LinkModel", "ChannelImpairments", "Channel",
           "ChannelStats", "Delivery", "load_signing_key", "validate_link_settings", "DEFAULT_GCS_SYSTEM_ID",
           "V2G", "G2V"]
