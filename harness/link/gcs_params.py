"""An aircraft's parameter set, as a ground station downloads it with the parameter protocol.

Names follow ArduPilot where the meaning is the same (SYSID_THISMAV, SYSID_MYGCS, SYSID_ENFORCE,
ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, and the SR1_* stream rates of the telemetry port); everything that is
the harness's own has the prefix ``HRN_`` (the planner's envelope and the assigned altitude) or
``HA_`` (the inner autopilot's gains, aircraft/autopilot.py, units dropped from the names to fit
MAVLink's 16 characters). Values go out as floats cast from their C type (integers as
MAV_PARAM_TYPE_INT*), ArduPilot's encoding, which AUTOPILOT_VERSION announces.

Only the stream rates can be written, and only when the run allows a watcher to change the flight
(``link.watcher.control``): every other parameter describes the aircraft or the experiment and is
read-only (the autopilot reads its gains once, and the planner's envelope is the scenario's).
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from harness.link import mavlink_dialect as mav2
from harness.link.settings import TELEMETRY
from harness.link.streams import STREAM_GROUPS

NAME_LEN = 16  # PARAM_VALUE.param_id: char[16], NUL-padded unless all 16 are used
_UNIT_SUFFIXES = ("_radps", "_mps2", "_mps", "_dps", "_s", "_m")
# ArduPilot's SRn_ parameter of each stream group the main telemetry has.
STREAM_PARAMS = {
    "SR1_EXT_STAT": mav2.MAV_DATA_STREAM_EXTENDED_STATUS,
    "SR1_POSITION": mav2.MAV_DATA_STREAM_POSITION,
    "SR1_EXTRA1": mav2.MAV_DATA_STREAM_EXTRA1,
    "SR1_EXTRA2": mav2.MAV_DATA_STREAM_EXTRA2,
}


@dataclass(frozen=True)
class Airframe:
    """What the parameter set shows of one aircraft: its profile (aircraft.profile.Profile), the
    autopilot's gains in effect (name -> value) and its assigned altitude (m MSL)."""

    profile: object
    gains: Mapping[str, float]
    altitude_msl_m: float


@dataclass
class Param:
    """One parameter: its MAV_PARAM_TYPE, how to read it, and how to write it (None: read-only)."""

    name: str
    type: int
    get: Callable[[], float]
    set: Callable[[float], None] | None = field(default=None)


def gain_param_name(gain: str) -> str:
    """``HA_`` + the gain's name in capitals without its unit suffix (e.g. roll_kp -> HA_ROLL_KP)."""
    base = gain
    for suf in _UNIT_SUFFIXES:
        if base.endswith(suf):
            base = base[: -len(suf)]
            break
    return "HA_" + base.upper()


def airframe_params(a: Airframe) -> dict[str, float]:
    """The read-only parameters of an airframe (SI units; angles in degrees)."""
    p = a.profile
    out = {
        "ROLL_LIMIT_DEG": float(p.max_bank_deg),
        "PTCH_LIM_MAX_DEG": float(p.max_pitch_deg),
        "HRN_ALT": float(a.altitude_msl_m),
        "HRN_CRUISE": float(p.cruise_mps),
        "HRN_STALL": float(p.stall_mps),
        "HRN_V_MIN": float(p.v_min_mps),
        "HRN_V_MAX": float(p.v_max_mps),
        "HRN_F_MAX": float(p.f_max_mps2),
        "HRN_F_W": float(p.f_w_mps2),
    }
    for gain, value in a.gains.items():
        out[gain_param_name(gain)] = float(value)
    return out


class ParamTable:
    """The parameters of one aircraft in a fixed order (their index is their place in it)."""

    def __init__(self, params: list[Param]) -> None:
        names = [p.name for p in params]
        bad = [n for n in names if not 0 < len(n) <= NAME_LEN or not n.isascii()]
        if bad or len(set(names)) != len(names):
            raise ValueError(f"parameter names must be unique ASCII of 1..{NAME_LEN} characters: {bad or names}")
        self.params = list(params)
        self._index = {p.name: i for i, p in enumerate(params)}

    def __len__(self) -> int:
        return len(self.params)

    def find(self, name: str, index: int) -> int | None:
        """The index of a parameter by name (when ``index`` is -1) or by index; None if there is none."""
        if index >= 0:
            return index if index < len(self.params) else None
        return self._index.get(name)

    def value_message(self, mav: mav2.MAVLink, i: int) -> mav2.MAVLink_message:
        p = self.params[i]
        return mav.param_value_encode(p.name.encode("ascii"), float(p.get()), p.type, len(self.params), i)


def build_table(sysid: int, gcs_sysid: int, schedule, stream_setter: Callable[[int, float], None] | None,
                airframe: Airframe | None) -> ParamTable:
    """The parameter set of aircraft ``sysid``. schedule: its main TelemetrySchedule (the SR1_* values
    are read from it); stream_setter(stream id, Hz) writes one (None: read-only)."""
    def const(v: float) -> Callable[[], float]:
        return lambda: v

    params = [Param("SYSID_THISMAV", mav2.MAV_PARAM_TYPE_INT16, const(float(sysid))),
              Param("SYSID_MYGCS", mav2.MAV_PARAM_TYPE_INT16, const(float(gcs_sysid))),
              Param("SYSID_ENFORCE", mav2.MAV_PARAM_TYPE_INT8, const(1.0))]
    for name, stream in STREAM_PARAMS.items():
        k = TELEMETRY.index(STREAM_GROUPS[stream][0])  # the group's rate is its first message's

        def get(k: int = k) -> float:
            per = schedule.period_us[k]
            return 1e6 / per if per > 0 else 0.0

        setter = None if stream_setter is None else (lambda hz, s=stream: stream_setter(s, hz))
        params.append(Param(name, mav2.MAV_PARAM_TYPE_REAL32, get, setter))
    if airframe is not None:
        params += [Param(n, mav2.MAV_PARAM_TYPE_REAL32, const(v)) for n, v in airframe_params(airframe).items()]
    return ParamTable(params)
