"""One JSBSim 6-DOF aircraft behind a small SI interface: apply commands, advance ticks, read state.

Frames and units: the local frame is ENU (x east, y north, z up) in metres with its origin at the
scenario origin's latitude/longitude at the ground elevation ``ground_alt_m`` (the scenario's
``origin.alt_m``), the same frame the link decodes telemetry into (pymap3d.geodetic2enu about
(lat0, lon0, h0 = ground_alt_m)). ENU z falls below the height above ground by d^2 / 2R with range d
(~8 m at 10 km) because the tangent plane leaves the curved Earth; the autopilot therefore holds the
height above the (flat) terrain, ``agl_m`` = alt_msl_m - ground_alt_m, against the reference's z. Heights are
WGS-84 ellipsoidal, taken as MSL (no geoid model; JSBSim's own planet is the same ellipsoid). Geodesy is
pymap3d's: the ENU origin and the ECEF->ENU rotation come from pymap3d at construction and are applied to
JSBSim's ECEF position and velocity on each read (ECEF->ENU is an exact affine map, so this is the pymap3d
result at a fraction of the per-call cost; JSBSim's ECEF agrees with pymap3d's geodetic2ecef to mm).

Speed: property-node handles are cached at construction (``FGPropertyManager.get_node``), so a read is
a C++ call with no string lookup; :meth:`advance` is a bare loop over ``FGFDMExec.run``.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Any

import jsbsim
import numpy as np
import pymap3d

from aircraft.profile import Profile
from aircraft.state import AircraftState, ControlCommands

FT_M = 0.3048  # metres per foot
KT_MPS = 1852.0 / 3600.0  # m/s per knot


class AircraftInitError(RuntimeError):
    """The aircraft could not be initialised (bad model, trim failure): one-line message."""


# Properties read by state() / divergence(), in the order the reader unpacks them.
_READ = (
    "simulation/sim-time-sec",
    "position/lat-geod-deg",
    "position/long-gc-deg",
    "position/h-sl-meters",
    "position/h-agl-ft",
    "position/ecef-x-ft",
    "position/ecef-y-ft",
    "position/ecef-z-ft",
    "velocities/ecef-x-fps",
    "velocities/ecef-y-fps",
    "velocities/ecef-z-fps",
    "attitude/phi-rad",
    "attitude/theta-rad",
    "attitude/psi-rad",
    "velocities/p-rad_sec",
    "velocities/q-rad_sec",
    "velocities/r-rad_sec",
    "velocities/vt-fps",
    "aero/alpha-rad",
    "fcs/throttle-cmd-norm",  # the command: throttle *positions* are model-scaled (f16: 0..2, >1 = afterburner)
    "fcs/left-aileron-pos-norm",
    "fcs/elevator-pos-norm",
    "fcs/rudder-pos-norm",
)


# state() builds AircraftState without its generated __init__ (19 frozen-field setattrs cost ~10 us, half
# of a state read) when the dataclass is exactly the one this module fills; otherwise the normal way.
_STATE_FIELDS = (
    "t_s", "lat_deg", "lon_deg", "alt_msl_m", "agl_m", "pos_enu_m", "vel_enu_mps", "roll_rad", "pitch_rad",
    "yaw_rad", "p_radps", "q_radps", "r_radps", "airspeed_mps", "alpha_rad", "throttle_norm", "aileron_norm",
    "elevator_norm", "rudder_norm",
)
_FAST_STATE = (
    tuple(f.name for f in dataclasses.fields(AircraftState)) == _STATE_FIELDS
    and not hasattr(AircraftState, "__post_init__") and "__slots__" not in vars(AircraftState)
)


def turbulence_seed(seed: int) -> int:
    """JSBSim random seed (>= 2; 0 and 1 give the same sequence) derived from a scenario seed."""
    s = int(np.random.SeedSequence(int(seed)).generate_state(1)[0])
    return 2 + s % (2**31 - 3)


def _check_inputs(profile: Profile, start_given: object, start: Sequence[float], wind_given: object,
                  wind: Sequence[float], nums: dict[str, float], turbulence_severity: int) -> None:
    """ValueError (one line naming the argument) for a start the wrapper cannot fly from."""
    name = profile.name
    for k, v in nums.items():
        if not math.isfinite(float(v)):
            raise ValueError(f"JSBSimAircraft({name}): {k} must be finite, got {v!r}")
    if len(start) != 2 or not all(map(math.isfinite, start)):
        raise ValueError(f"JSBSimAircraft({name}): start_enu_m must be finite (x, y), got {start_given!r}")
    if len(wind) != 3 or not all(map(math.isfinite, wind)):
        raise ValueError(f"JSBSimAircraft({name}): wind_ned_mps must be finite (n, e, d), got {wind_given!r}")
    if nums["fdm_hz"] <= 0 or nums["speed_mps"] <= 0:
        raise ValueError(f"JSBSimAircraft({name}): fdm_hz and speed_mps must be > 0")
    if nums["alt_msl_m"] - nums["ground_alt_m"] <= profile.min_agl_m:
        raise ValueError(
            f"JSBSimAircraft({name}): alt_msl_m={nums['alt_msl_m']:g} is not above the ground "
            f"({nums['ground_alt_m']:g} m + min_agl_m {profile.min_agl_m:g})"
        )
    sev = int(turbulence_severity)
    if sev != turbulence_severity or not 0 <= sev <= 7:
        raise ValueError(f"JSBSimAircraft({name}): turbulence_severity must be an integer 0..7, got {turbulence_severity!r}")


def _new_fdm(profile: Profile, dt_s: float) -> jsbsim.FGFDMExec:
    """A quiet JSBSim FDM of the profile's model at step dt_s (s)."""
    # Quiet: the logger must be set before the FDM is built (it is per thread); debug level 0 stops
    # the model-loading report that the logger alone lets through.
    if hasattr(jsbsim, "set_logger"):
        jsbsim.set_logger(jsbsim.DefaultLogger(jsbsim.LogLevel.ERROR))
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    if not fdm.load_model(profile.jsbsim_model):
        raise AircraftInitError(f"profile {profile.name}: JSBSim cannot load model {profile.jsbsim_model!r}")
    fdm.disable_output()  # no CSV files or sockets from models that declare outputs
    fdm.set_dt(dt_s)
    return fdm


class JSBSimAircraft:
    """A trimmed JSBSim aircraft at a geodetic point.

    profile: the airframe. origin_lat_deg, origin_lon_deg: geodetic origin of the local ENU frame (deg).
    ground_alt_m: flat terrain elevation (m MSL). start_enu_m: (x, y) start position in the local frame (m).
    alt_msl_m: start altitude (m MSL). heading_deg: initial heading, clockwise from north (deg).
    speed_mps: initial true airspeed (m/s). fdm_hz: FDM rate (Hz). seed: scenario-level seed for this
    aircraft (give each aircraft its own; the turbulence seed is derived from it). wind_ned_mps: steady wind
    the air moves *towards* (north, east, down) in m/s. turbulence_severity: MIL-SPEC Dryden severity 0..7
    (0 = off). turbulence_windspeed_20ft_mps: wind speed at 20 ft AGL for the low-altitude MIL-SPEC model (m/s).
    """

    def __init__(
        self,
        profile: Profile,
        *,
        origin_lat_deg: float,
        origin_lon_deg: float,
        ground_alt_m: float,
        start_enu_m: Sequence[float],
        alt_msl_m: float,
        heading_deg: float,
        speed_mps: float,
        fdm_hz: float,
        seed: int,
        wind_ned_mps: Sequence[float] = (0.0, 0.0, 0.0),
        turbulence_severity: int = 0,
        turbulence_windspeed_20ft_mps: float = 0.0,
    ) -> None:
        self.profile = profile
        start = [float(v) for v in start_enu_m]
        wind = [float(v) for v in wind_ned_mps]
        _check_inputs(profile, start_enu_m, start, wind_ned_mps, wind, dict(
            origin_lat_deg=origin_lat_deg, origin_lon_deg=origin_lon_deg, ground_alt_m=ground_alt_m,
            alt_msl_m=alt_msl_m, heading_deg=heading_deg, speed_mps=speed_mps, fdm_hz=fdm_hz,
            turbulence_windspeed_20ft_mps=turbulence_windspeed_20ft_mps), turbulence_severity)
        self._dt = 1.0 / float(fdm_hz)
        self._origin = (float(origin_lat_deg), float(origin_lon_deg), float(ground_alt_m))
        self.turbulence_seed = turbulence_seed(seed)
        self._fdm = _new_fdm(profile, self._dt)
        self._initial_conditions(start, float(alt_msl_m), float(ground_alt_m), float(heading_deg), float(speed_mps))
        self._trim(speed_mps, alt_msl_m)
        if any(wind):
            self._enter_wind(wind, heading_deg, speed_mps)
        if turbulence_severity > 0:
            fdm = self._fdm
            fdm["atmosphere/turb-type"] = 3  # MIL-SPEC Dryden
            fdm["atmosphere/turbulence/milspec/severity"] = int(turbulence_severity)
            fdm["atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps"] = turbulence_windspeed_20ft_mps / FT_M
        self._enu_frame()
        self._bind_properties()
        self.divergence_detail = ""
        self._last_vals: list[float] | None = None
        # divergence() thresholds in the units JSBSim reports: agl ft, vc kt, alpha/bank/pitch rad.
        self._limits = (
            profile.min_agl_m / FT_M, profile.stall_mps / KT_MPS, math.radians(profile.stall_alpha_deg),
            math.radians(max(60.0, 2 * profile.max_bank_deg)), math.radians(2 * profile.max_pitch_deg),
        )

    # -- construction helpers -------------------------------------------------------------------------
    def _initial_conditions(self, start: Sequence[float], alt_msl_m: float, ground_alt_m: float, heading_deg: float,
                            speed_mps: float) -> None:
        """Place the aircraft (m MSL, deg, m/s) and run JSBSim's initial conditions, engine running."""
        fdm, name = self._fdm, self.profile.name
        # Start point: the geodetic point at ENU (x, y, z) whose ellipsoidal height is alt_msl_m
        # (z found by a few fixed-point steps, since the ENU vertical is not the local vertical off-origin).
        lat0, lon0, h0 = self._origin
        z = alt_msl_m - ground_alt_m
        for _ in range(4):
            lat, lon, h = pymap3d.enu2geodetic(start[0], start[1], z, lat0, lon0, h0)
            z -= float(h) - alt_msl_m
        lat, lon, _ = pymap3d.enu2geodetic(start[0], start[1], z, lat0, lon0, h0)
        fdm["simulation/randomseed"] = self.turbulence_seed
        # IC order matters: position first, speed last (setting latitude after the speed changes it).
        fdm["ic/terrain-elevation-ft"] = ground_alt_m / FT_M
        fdm["ic/lat-geod-deg"] = float(lat)
        fdm["ic/long-gc-deg"] = float(lon)
        fdm["ic/h-sl-ft"] = alt_msl_m / FT_M
        fdm["ic/psi-true-deg"] = heading_deg % 360.0
        fdm["ic/gamma-deg"] = 0.0
        fdm["ic/vt-fps"] = speed_mps / FT_M
        if not fdm.run_ic():
            raise AircraftInitError(f"profile {name}: JSBSim run_ic failed")
        fdm["propulsion/set-running"] = -1

    def _enu_frame(self) -> None:
        """ECEF -> ENU as an affine map from pymap3d: the origin and the rotation's rows (m and ft)."""
        lat0, lon0, h0 = self._origin
        ox, oy, oz = pymap3d.geodetic2ecef(lat0, lon0, h0)
        self._ecef0 = (float(ox), float(oy), float(oz))
        rows = [pymap3d.ecef2enuv(*unit, lat0, lon0) for unit in ((1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0))]
        # rows[j] is the ENU image of ECEF unit j: the matrix is its transpose.
        self._R = tuple(tuple(float(rows[j][i]) for j in range(3)) for i in range(3))
        self._R_ft = tuple(self._R[i][j] * FT_M for i in range(3) for j in range(3))
        self._ecef0_ft = tuple(c / FT_M for c in self._ecef0)

    def _bind_properties(self) -> None:
        """The property nodes read every tick and the command setters, looked up once."""
        fdm, profile = self._fdm, self.profile
        pm = fdm.get_property_manager()

        def node(path: str) -> Any:
            n = pm.get_node(path)
            if n is None:
                raise AircraftInitError(f"profile {profile.name}: model {profile.jsbsim_model} lacks property {path}")
            return n

        self._nodes = tuple(node(p) for p in _READ)
        n_eng = max(1, fdm.get_propulsion().get_num_engines())
        thr = ["fcs/throttle-cmd-norm"] + [f"fcs/throttle-cmd-norm[{i}]" for i in range(1, n_eng)]
        self._cmd_nodes = (node("fcs/aileron-cmd-norm"), node("fcs/elevator-cmd-norm"), node("fcs/rudder-cmd-norm"))
        self._thr_nodes = tuple(node(p) for p in thr)
        self._cmd_setters = tuple(n.set_double_value for n in self._cmd_nodes)
        self._thr_setters = tuple(n.set_double_value for n in self._thr_nodes)
        self._vc_node = node("velocities/vc-kts")
        self._wow_node = node("gear/wow")
        self._run = fdm.run

    def _trim(self, speed_mps: float, alt_msl_m: float) -> None:
        fdm = self._fdm
        try:
            fdm["simulation/do_simple_trim"] = 1  # full trim
            return
        except jsbsim.TrimFailureError:
            pass
        # Fall back to a longitudinal-only trim from fresh initial conditions before giving up.
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        try:
            fdm["simulation/do_simple_trim"] = 0
        except jsbsim.TrimFailureError:
            raise AircraftInitError(
                f"profile {self.profile.name}: JSBSim trim failed at {speed_mps:g} m/s true airspeed, "
                f"{alt_msl_m:g} m MSL (model {self.profile.jsbsim_model}); try a speed near "
                f"cruise_mps={self.profile.cruise_mps:g}"
            ) from None

    def _enter_wind(self, wind: list[float], heading_deg: float, speed_mps: float) -> None:
        """Put the still-air trim into the steady wind.

        JSBSim's IC with ic/vw-* did not give the asked airspeed and heading, and run_ic()/trim reset the
        atmosphere's wind; a steady wind does not change the air-relative trim, so: keep the trimmed
        controls and attitude, restart with the *ground* velocity = air velocity + wind, then set the wind.
        """
        fdm = self._fdm
        alpha, theta = fdm["aero/alpha-deg"], fdm["attitude/theta-deg"]
        psi = math.radians(heading_deg)
        gamma = math.radians(theta - alpha)
        v_air = (speed_mps * math.cos(gamma) * math.cos(psi), speed_mps * math.cos(gamma) * math.sin(psi),
                 -speed_mps * math.sin(gamma))
        fdm["ic/theta-deg"] = theta
        fdm["ic/vn-fps"] = (v_air[0] + wind[0]) / FT_M
        fdm["ic/ve-fps"] = (v_air[1] + wind[1]) / FT_M
        fdm["ic/vd-fps"] = (v_air[2] + wind[2]) / FT_M
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        fdm["atmosphere/wind-north-fps"] = wind[0] / FT_M
        fdm["atmosphere/wind-east-fps"] = wind[1] / FT_M
        fdm["atmosphere/wind-down-fps"] = wind[2] / FT_M
        fdm.run()  # one tick so the derived properties (airspeed, alpha) see the wind
        fdm.set_sim_time(0.0)

    # -- stepping -------------------------------------------------------------------------------------
    @property
    def t_s(self) -> float:
        """Simulated time (s)."""
        return self._nodes[0].get_double_value()

    @property
    def dt_s(self) -> float:
        """FDM tick (s)."""
        return self._dt

    @property
    def fdm(self) -> jsbsim.FGFDMExec:
        """The underlying FGFDMExec (for tests and tools that need a property not exposed here)."""
        self._last_vals = None  # the caller may change the state behind our back
        return self._fdm

    def apply(self, cmd: ControlCommands) -> None:
        """Set the FCS commands (held until the next call); values are clipped to their ranges."""
        a, e, r, t = cmd.aileron, cmd.elevator, cmd.rudder, cmd.throttle
        isfinite = math.isfinite
        if not (isfinite(a) and isfinite(e) and isfinite(r) and isfinite(t)):
            raise ValueError(f"non-finite control command {cmd!r}")
        # called every autopilot tick of every aircraft: the clips as inline comparisons, not min/max calls
        set_a, set_e, set_r = self._cmd_setters
        set_a(-1.0 if a < -1.0 else 1.0 if a > 1.0 else a)
        set_e(-1.0 if e < -1.0 else 1.0 if e > 1.0 else e)
        set_r(-1.0 if r < -1.0 else 1.0 if r > 1.0 else r)
        t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
        for set_t in self._thr_setters:
            set_t(t)

    def set_gust_ned(self, north_mps: float, east_mps: float, down_mps: float = 0.0) -> None:
        """A gust (m/s, the air moving towards north, east, down) added to the steady wind and the
        turbulence, held until the next call (JSBSim's atmosphere/gust-*-fps)."""
        fdm = self._fdm
        fdm["atmosphere/gust-north-fps"] = north_mps / FT_M
        fdm["atmosphere/gust-east-fps"] = east_mps / FT_M
        fdm["atmosphere/gust-down-fps"] = down_mps / FT_M
        self._last_vals = None

    def reset_clock(self) -> None:
        """Set the simulated time to 0 (s) without touching the state: a lead-in flown before the
        scenario's start ends at t = 0 (aircraft.settle)."""
        self._fdm.set_sim_time(0.0)
        self._last_vals = None

    def advance(self, n_ticks: int) -> None:
        """Integrate n_ticks FDM steps of dt_s each."""
        run = self._run
        for _ in range(int(n_ticks)):
            run()
        self._last_vals = None

    # -- reading --------------------------------------------------------------------------------------
    def state(self) -> AircraftState:
        """The current truth state in SI and local ENU."""
        vals = [n.get_double_value() for n in self._nodes]
        self._last_vals = vals  # divergence() at the same instant reuses them
        (t, lat, lon, h, agl_ft, xf, yf, zf, vxf, vyf, vzf, phi, theta, psi, p, q, r, vt_fps, alpha,
         thr, ail, ele, rud) = vals
        # ECEF (ft) -> ENU (m): R_ft = R * 0.3048 and the origin in feet, both fixed at construction.
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = self._R_ft
        ox, oy, oz = self._ecef0_ft
        dx, dy, dz = xf - ox, yf - oy, zf - oz
        pos = np.array((r00 * dx + r01 * dy + r02 * dz, r10 * dx + r11 * dy + r12 * dz, r20 * dx + r21 * dy + r22 * dz))
        vel = np.array((r00 * vxf + r01 * vyf + r02 * vzf, r10 * vxf + r11 * vyf + r12 * vzf,
                        r20 * vxf + r21 * vyf + r22 * vzf))
        values = (t, lat, lon, h, agl_ft * FT_M, pos, vel, phi, theta, psi, p, q, r, vt_fps * FT_M, alpha, thr, ail,
                  ele, rud)
        if _FAST_STATE:
            st = object.__new__(AircraftState)
            st.__dict__.update(zip(_STATE_FIELDS, values))
            return st
        return AircraftState(**dict(zip(_STATE_FIELDS, values)))  # type: ignore[arg-type]

    def divergence(self) -> str | None:
        """Why the aircraft's state can no longer be trusted, or None.

        'non-finite state': NaN/inf in position, velocity or attitude. 'stall': calibrated airspeed below
        the profile's stall_mps or angle of attack above stall_alpha_deg. 'ground contact': below
        min_agl_m above the terrain or weight on wheels. 'upset': bank beyond 2 x max_bank_deg (at least
        60 deg) or pitch beyond 2 x max_pitch_deg. The numbers are in ``divergence_detail``. Not latched:
        the caller decides whether one bad tick ends the run.
        """
        vals = self._last_vals
        if vals is None or vals[0] != self._nodes[0].get_double_value():
            vals = [n.get_double_value() for n in self._nodes]
        # Fast path (every tick of every aircraft): thresholds pre-converted to JSBSim units; a NaN or
        # inf anywhere makes the sum non-finite.
        lim = self._limits
        vc_kts = self._vc_node.get_double_value()
        if (math.isfinite(sum(vals)) and vals[4] >= lim[0] and vc_kts >= lim[1] and vals[18] <= lim[2]
                and -lim[3] <= vals[11] <= lim[3] and -lim[4] <= vals[12] <= lim[4]
                and self._wow_node.get_double_value() <= 0.5):
            self.divergence_detail = ""
            return None
        prof = self.profile
        if not all(map(math.isfinite, vals)):
            bad = [p for p, v in zip(_READ, vals) if not math.isfinite(v)]
            self.divergence_detail = f"non-finite {bad[0]}"
            return "non-finite state"
        agl_m = vals[4] * FT_M
        if agl_m < prof.min_agl_m or self._wow_node.get_double_value() > 0.5:
            self.divergence_detail = f"height above ground {agl_m:.1f} m (min {prof.min_agl_m:g} m)"
            return "ground contact"
        vc = self._vc_node.get_double_value() * KT_MPS
        alpha_deg = math.degrees(vals[18])
        if vc < prof.stall_mps or alpha_deg > prof.stall_alpha_deg:
            self.divergence_detail = (
                f"calibrated airspeed {vc:.1f} m/s (stall {prof.stall_mps:g}), alpha {alpha_deg:.1f} deg "
                f"(stall {prof.stall_alpha_deg:g})"
            )
            return "stall"
        bank_deg, pitch_deg = math.degrees(abs(vals[11])), math.degrees(abs(vals[12]))
        if bank_deg > max(60.0, 2 * prof.max_bank_deg) or pitch_deg > 2 * prof.max_pitch_deg:
            self.divergence_detail = f"bank {bank_deg:.0f} deg, pitch {pitch_deg:.0f} deg"
            return "upset"
        self.divergence_detail = ""
        return None
