"""Airframe profiles: the JSBSim model, the envelope handed to the planner, and the autopilot gains.

A profile is a YAML file in ``aircraft/profiles/<name>.yaml`` (packaged) or any path. It loads into the
frozen :class:`Profile`; unknown keys, missing keys and bad values raise :class:`ProfileError` with a
one-line message naming the file, the key and what is allowed.

Units: SI inside (m, s, m/s, m/s^2); angles in the YAML and in the ``*_deg`` fields are degrees, because
that is how people write envelopes; the ``*_rad`` properties convert.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

G0_MPS2 = 9.80665  # standard gravity (m/s^2)

PROFILE_DIR = Path(__file__).resolve().parent / "profiles"

# Autopilot gains a profile may set (aircraft/autopilot.py documents each; its defaults fill the rest).
GAIN_NAMES: tuple[str, ...] = (
    "pos_wn_radps",  # lateral tracking loop natural frequency (rad/s)
    "pos_zeta",  # lateral tracking loop damping ratio
    "along_wn_radps",  # along-track tracking loop natural frequency (rad/s)
    "along_zeta",  # along-track damping ratio
    "acc_cmd_max_mps2",  # cap on the commanded horizontal acceleration (m/s^2)
    "along_cmd_max_mps2",  # cap on its along-track part (m/s^2)
    "acc_tau_s",  # low-pass time constant of the measured ground acceleration (s)
    "preview_s",  # how far ahead the plan's acceleration is fed forward (s; 0 = none)
    "lat_acc_k",  # extra lateral acceleration per m/s^2 of lateral acceleration error (-)
    "lat_acc_ki",  # integral of the lateral acceleration error (1/s)
    "roll_kp",  # aileron per rad of bank error
    "roll_kd",  # aileron per rad/s of roll rate
    "roll_ki",  # aileron per rad*s of integrated bank error
    "bank_rate_max_dps",  # slew limit on the bank command (deg/s)
    "yaw_kr",  # rudder per rad/s of yaw-rate error against the coordinated-turn yaw rate
    "alt_kp",  # climb-rate command per metre of altitude error (1/s)
    "climb_max_mps",  # cap on the climb-rate command (m/s)
    "speed_weight",  # elevator's share of the along-track acceleration, 0 (altitude hold) .. 1 (speed)
    "alt_guard_m",  # height error beyond which that share fades out (to 0 at twice it) (m)
    "balance_kp",  # pitch command per rad of energy-balance error (rad per rad)
    "balance_ki",  # integral of the same (1/s)
    "pitch_turn_ff",  # extra pitch per unit of (1/cos(bank) - 1) (rad)
    "pitch_kp",  # elevator per rad of pitch error (nose-down positive, so applied with a minus)
    "pitch_kd",  # elevator per rad/s of pitch-rate error
    "thr_kp",  # throttle per m/s^2 of total energy-rate error
    "thr_ki",  # throttle per (m/s^2 * s) of the same, integrated
    "thr_turn_ff",  # throttle per unit of (1/cos(bank) - 1)
    "throttle_min",  # throttle limits (0..1)
    "throttle_max",
)


class ProfileError(ValueError):
    """A bad profile: the message is one line naming the file, the key and the allowed values."""


@dataclass(frozen=True)
class Profile:
    """An airframe: JSBSim model, envelope and autopilot gains (SI; angles in degrees).

    name: profile name. jsbsim_model: JSBSim aircraft directory name (e.g. ``c172p``).
    cruise_mps: trimmed cruise true airspeed (m/s). stall_mps: clean 1-g stall speed (m/s, true, at the
    default altitude). v_min_mps, v_max_mps: the planner's speed band (ground speed, m/s), inside the safe
    envelope with margin to the stall in a turn at max bank. f_lat_max_mps2: lateral acceleration the
    airframe gives at cruise from max bank (g tan(bank)). f_along_max_mps2: along-track acceleration it
    gives (the smaller of full-throttle gain and idle loss at cruise, at constant altitude). f_max_mps2:
    the planner's force bound F (m/s^2), no more than the smaller of the two, since the planner's force
    polygon is isotropic. f_max_rationale: which limit binds and the measured figures.
    f_w_mps2: the per-axis disturbance bound F_w the planner may assume (m/s^2); f_w_rationale: how it was
    measured (tools/calibrate_airframe.py). max_bank_deg, max_pitch_deg: autopilot limits (deg).
    stall_alpha_deg: angle of attack above which the wrapper calls the aircraft stalled (deg).
    min_agl_m: below this height above ground the wrapper reports ground contact (m).
    default_altitude_m: typical altitude (m MSL) for this type. gains: autopilot gains (names in
    :data:`GAIN_NAMES`). source: the file it was loaded from ('' if built in code).
    """

    name: str
    jsbsim_model: str
    cruise_mps: float
    stall_mps: float
    v_min_mps: float
    v_max_mps: float
    f_lat_max_mps2: float
    f_along_max_mps2: float
    f_max_mps2: float
    f_max_rationale: str
    f_w_mps2: float
    f_w_rationale: str
    max_bank_deg: float
    max_pitch_deg: float
    stall_alpha_deg: float
    min_agl_m: float
    default_altitude_m: float
    gains: Mapping[str, float] = field(default_factory=dict)
    description: str = ""
    # the highest altitude (m MSL) the type climbs to (its service ceiling); inf when the profile gives none
    service_ceiling_m: float = math.inf
    source: str = ""

    @property
    def max_bank_rad(self) -> float:
        return math.radians(self.max_bank_deg)

    @property
    def max_pitch_rad(self) -> float:
        return math.radians(self.max_pitch_deg)

    @property
    def max_turn_rate_dps(self) -> float:
        """Turn rate at cruise and max bank (deg/s): g tan(bank) / V."""
        return math.degrees(G0_MPS2 * math.tan(self.max_bank_rad) / self.cruise_mps)

    @property
    def min_turn_radius_m(self) -> float:
        """Turn radius at cruise and max bank (m): V^2 / (g tan(bank))."""
        return self.cruise_mps**2 / (G0_MPS2 * math.tan(self.max_bank_rad))

    @property
    def planner_turn_radius_m(self) -> float:
        """Tightest turn the planner can ask at v_min with |u| <= f_max (m)."""
        return self.v_min_mps**2 / self.f_max_mps2


_NUMERIC = (
    "cruise_mps", "stall_mps", "v_min_mps", "v_max_mps", "f_lat_max_mps2", "f_along_max_mps2",
    "f_max_mps2", "f_w_mps2", "max_bank_deg", "max_pitch_deg", "stall_alpha_deg", "min_agl_m",
    "default_altitude_m",
)
_TEXT = ("name", "jsbsim_model", "f_max_rationale", "f_w_rationale")
_OPTIONAL = {"description": "", "gains": {}, "service_ceiling_m": math.inf}
_ALLOWED = tuple(f.name for f in fields(Profile) if f.name != "source")


def _fail(src: str, key: str, msg: str) -> ProfileError:
    return ProfileError(f"{src}: {key}: {msg}")


# `harness calibrate` writes <profile>.calibration.yaml beside a profile: those files are not profiles.
CALIBRATION_SUFFIX = ".calibration.yaml"


def available_profiles() -> list[str]:
    """Names of the packaged profiles."""
    return sorted(p.stem for p in PROFILE_DIR.glob("*.yaml") if not p.name.endswith(CALIBRATION_SUFFIX))


def _resolve(name_or_path: str) -> Path:
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") or p.parent != Path("."):
        if not p.is_file():
            raise ProfileError(f"{p}: no such profile file")
        return p
    cand = PROFILE_DIR / f"{name_or_path}.yaml"
    if not cand.is_file():
        raise ProfileError(
            f"{name_or_path}: unknown profile; allowed: {', '.join(available_profiles())} or a path to a .yaml"
        )
    return cand


def profile_from_dict(data: Any, src: str = "<dict>") -> Profile:
    """Validate a mapping (as read from YAML) into a :class:`Profile`; ``src`` names it in errors."""
    if not isinstance(data, Mapping):
        raise ProfileError(f"{src}: the file must hold a mapping of keys; allowed: {', '.join(_ALLOWED)}")
    unknown = sorted(set(map(str, data)) - set(_ALLOWED))
    if unknown:
        raise _fail(src, unknown[0], f"unknown key; allowed: {', '.join(_ALLOWED)}")
    missing = [k for k in _ALLOWED if k not in data and k not in _OPTIONAL]
    if missing:
        raise _fail(src, missing[0], "missing required key")
    vals: dict[str, Any] = {}
    for k in _TEXT:
        v = data[k]
        if not isinstance(v, str) or not v.strip():
            raise _fail(src, k, f"must be a non-empty string, got {v!r}")
        vals[k] = v.strip()
    for k in _NUMERIC:
        v = data[k]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise _fail(src, k, f"must be a finite number, got {v!r}")
        vals[k] = float(v)
    desc = data.get("description", "")
    if not isinstance(desc, str):
        raise _fail(src, "description", f"must be a string, got {desc!r}")
    vals["description"] = desc.strip()
    ceiling = data.get("service_ceiling_m", math.inf)
    if isinstance(ceiling, bool) or not isinstance(ceiling, (int, float)) or not ceiling > 0:
        raise _fail(src, "service_ceiling_m", f"must be a number > 0 (m MSL), got {ceiling!r}")
    vals["service_ceiling_m"] = float(ceiling)

    positive = [k for k in _NUMERIC if k not in ("min_agl_m",)]
    for k in positive:
        if vals[k] <= 0:
            raise _fail(src, k, f"must be > 0, got {vals[k]:g}")
    if vals["min_agl_m"] < 0:
        raise _fail(src, "min_agl_m", f"must be >= 0, got {vals['min_agl_m']:g}")
    if not vals["stall_mps"] < vals["v_min_mps"] < vals["v_max_mps"]:
        raise _fail(
            src, "v_min_mps",
            f"need stall_mps < v_min_mps < v_max_mps, got {vals['stall_mps']:g}, {vals['v_min_mps']:g}, "
            f"{vals['v_max_mps']:g}",
        )
    if not vals["v_min_mps"] <= vals["cruise_mps"] <= vals["v_max_mps"]:
        raise _fail(src, "cruise_mps", f"must lie in [v_min_mps, v_max_mps], got {vals['cruise_mps']:g}")
    if not 0 < vals["max_bank_deg"] < 75:
        raise _fail(src, "max_bank_deg", f"allowed: 0 < max_bank_deg < 75, got {vals['max_bank_deg']:g}")
    if not 0 < vals["max_pitch_deg"] < 45:
        raise _fail(src, "max_pitch_deg", f"allowed: 0 < max_pitch_deg < 45, got {vals['max_pitch_deg']:g}")
    bound = min(vals["f_lat_max_mps2"], vals["f_along_max_mps2"])
    if vals["f_max_mps2"] > bound * (1 + 1e-9):
        raise _fail(
            src, "f_max_mps2",
            f"must not exceed min(f_lat_max_mps2, f_along_max_mps2) = {bound:g}, got {vals['f_max_mps2']:g}",
        )
    if vals["f_w_mps2"] >= vals["f_max_mps2"]:
        raise _fail(src, "f_w_mps2", f"must be < f_max_mps2 = {vals['f_max_mps2']:g}, got {vals['f_w_mps2']:g}")

    gains = data.get("gains", {}) or {}
    if not isinstance(gains, Mapping):
        raise _fail(src, "gains", f"must be a mapping; allowed keys: {', '.join(GAIN_NAMES)}")
    clean: dict[str, float] = {}
    for k, v in gains.items():
        if k not in GAIN_NAMES:
            raise _fail(src, f"gains.{k}", f"unknown gain; allowed: {', '.join(GAIN_NAMES)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise _fail(src, f"gains.{k}", f"must be a finite number, got {v!r}")
        clean[k] = float(v)
    lo, hi = clean.get("throttle_min", 0.0), clean.get("throttle_max", 1.0)
    if not 0.0 <= lo < hi <= 1.0:
        raise _fail(src, "gains.throttle_max", f"need 0 <= throttle_min < throttle_max <= 1, got {lo:g}, {hi:g}")
    vals["gains"] = MappingProxyType(clean)
    vals["source"] = src
    return Profile(**vals)


class _UniqueKeyLoader(yaml.SafeLoader):
    """YAML's safe loader, refusing a key given twice in one mapping (the second would win silently)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: set = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def load_profile(name_or_path: str) -> Profile:
    """Load a profile by name (``aircraft/profiles/<name>.yaml``) or by path to a YAML file."""
    path = _resolve(str(name_or_path))
    try:
        data = yaml.load(path.read_text(encoding="utf-8"), Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader
    except UnicodeDecodeError:
        raise ProfileError(f"{path}: not UTF-8 text; a profile is a YAML file") from None
    except yaml.YAMLError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise ProfileError(f"{path}: not valid YAML: {first}") from None
    except OSError as exc:
        raise ProfileError(f"{path}: cannot read: {exc.strerror}") from None
    return profile_from_dict(data, str(path))
