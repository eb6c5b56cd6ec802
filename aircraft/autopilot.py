"""Inner autopilot: make a fixed-wing aircraft fly a planned (position, velocity, acceleration) reference.

The planner's model is a double integrator: over each planner step it asks for a constant horizontal
acceleration and re-plans from the measured state at the next step. The audit judges the autopilot by
w_k = B^+ (x_{k+1} - A x_k) - u_k, which weighs an acceleration error early in a step about ten times more
than one at its end (T = 5 s). So this autopilot is built to fly the *acceleration* the plan asks, as
soon as it asks it, with feedback on what the aircraft actually does:

* Horizontal command (every call, at the autopilot rate): a_cmd = a_ff + PD on the tracking error
  (ENU, ground frame), resolved along and across the *air* track (unit t = (v - wind) / |v - wind|),
  each direction with its own (wn, zeta), capped at acc_cmd_max_mps2 (the along part also at
  along_cmd_max_mps2, about what thrust sustains). In a steady wind the ground
  acceleration is the air-relative one, so the air track is where bank and thrust act: the lateral part
  is a coordinated turn, the along part a change of airspeed. a_ff is the plan's acceleration
  ``preview_s`` ahead when the caller gives it (``Reference.acc_ahead_mps2``): it makes up for the
  airframe's lag at the planner's input steps.
* Measured acceleration: the difference of successive ground velocities, low-passed (acc_tau_s). Both
  channels close a loop on it, which turns gusts, sideslip and engine lag into errors the autopilot
  corrects within the step instead of position errors it notices seconds later.
* Lateral: bank phi_cmd = atan(a_lat' / g) with a_lat' = a_lat + lat_acc_k (a_lat - a_lat_meas) + an
  integral (lat_acc_ki) of the same error (the lateral integral action: it absorbs side force and
  turn-entry biases); limited to max_bank and slew-limited; bank -> aileron by PID with roll-rate
  damping; rudder drives the body yaw rate to the coordinated value (g / V_a) sin(phi).
* Along-track and vertical: total-energy control. The throttle answers the total specific energy rate
  error (along acceleration plus g times flight-path angle, m/s^2) by PI (its integral absorbs the
  trim throttle and drag); the elevator shares the energy between speed and height: the pitch command
  acts on the balance error (1 - s) (gamma_cmd - gamma) - s (a_along - a_meas) / g by PI
  (balance_kp, balance_ki; the integral is the along-track integral action, it absorbs the trim angle
  of attack). With speed_weight s = 1 the elevator flies the along-track acceleration (a 1-s pitch
  response instead of the ~1.5-s lag of a propeller's rpm) and the height is held through the throttle's
  energy loop, so the aircraft trades a few metres of height for the plan's speed changes; s = 0 is a
  classic altitude hold with throttle on speed. The trade is bounded: beyond alt_guard_m of height
  error the speed share fades to 0 at twice that error.
* Pitch -> elevator by PD with the coordinated-turn pitch rate removed from the damping term, plus a
  load-factor feed-forward in turns (pitch_turn_ff; throttle: thr_turn_ff).

Altitude: ``ref.pos_m[2]`` is the assigned height above the local frame's origin level, i.e. altitude MSL
minus the origin's ground elevation (ENU z of the assigned altitude at the origin). It is compared with
``state.agl_m``, the height above the flat terrain, which is that same datum everywhere; ENU z itself
departs from it with range by the Earth's curvature (d^2 / 2R, ~8 m at 10 km). ``ref.vel_mps[2]`` is the
commanded climb rate (m/s), compared with the ENU vertical velocity. Sign conventions are JSBSim's:
positive elevator = nose down, positive aileron = right roll, positive rudder = nose left.

Pure Python floats on purpose: the loop runs 5 aircraft x 40 Hz and numpy's per-call overhead on 2-vectors
would dominate.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from types import MappingProxyType

from aircraft.profile import G0_MPS2, GAIN_NAMES, Profile
from aircraft.state import AircraftState, ControlCommands, Reference

# Defaults tuned on c172p with tools/calibrate_airframe.py (the w of the planner's own manoeuvres, calm
# air to MIL-SPEC severity 3); a profile's ``gains`` override any of them (names: aircraft.profile.GAIN_NAMES).
DEFAULT_GAINS: dict[str, float] = {
    "pos_wn_radps": 0.5,
    "pos_zeta": 0.9,
    "along_wn_radps": 0.5,
    "along_zeta": 1.0,
    "acc_cmd_max_mps2": 8.0,
    "along_cmd_max_mps2": 1.2,
    "acc_tau_s": 0.1,
    "preview_s": 0.3,
    "lat_acc_k": 1.5,
    "lat_acc_ki": 0.0,
    "roll_kp": 3.0,
    "roll_kd": 0.6,
    "roll_ki": 0.2,
    "bank_rate_max_dps": 45.0,
    "yaw_kr": 2.0,
    "alt_kp": 0.4,
    "climb_max_mps": 4.0,
    "speed_weight": 1.0,
    "alt_guard_m": 20.0,
    "balance_kp": 2.5,
    "balance_ki": 0.8,
    "pitch_turn_ff": 0.06,
    "pitch_kp": 2.0,
    "pitch_kd": 0.6,
    "thr_kp": 0.3,
    "thr_ki": 0.03,
    "thr_turn_ff": 0.3,
    "throttle_min": 0.0,
    "throttle_max": 1.0,
}
assert set(DEFAULT_GAINS) == set(GAIN_NAMES), "gain names out of sync with aircraft.profile.GAIN_NAMES"

# The gains step_floats reads every tick, in the order it unpacks them.
_TICK_GAINS = ("acc_cmd_max_mps2", "along_cmd_max_mps2", "lat_acc_k", "lat_acc_ki", "roll_ki", "roll_kp", "roll_kd",
               "yaw_kr", "climb_max_mps", "alt_kp", "alt_guard_m", "speed_weight", "balance_ki", "balance_kp",
               "pitch_turn_ff", "pitch_kp", "pitch_kd", "throttle_min", "throttle_max", "thr_kp", "thr_turn_ff",
               "thr_ki")

# Bound on the lateral integral (m/s^2): it corrects biases, never flies the turn itself.
_LAT_INT_MAX_MPS2 = 0.5


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


class Autopilot:
    """Tracks a :class:`Reference` for one aircraft.

    profile: the airframe (limits and gains). dt_s: the autopilot period (s), the time between calls.
    wind_ned_mps: the steady wind the air moves *towards* (north, east, down; m/s), as JSBSimAircraft
    takes it: the air track the autopilot banks and accelerates along is the ground velocity less it
    (turbulence is left to the feedback). ``preview_s``: how far ahead (s) the caller should sample the
    plan's acceleration for ``Reference.acc_ahead_mps2``. ``last_debug`` holds the intermediate commands
    of the last step (SI: rad, m/s, m/s^2). The gains are read at construction (the per-tick constants
    are derived from them once).
    """

    def __init__(self, profile: Profile, dt_s: float, *, wind_ned_mps: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise ValueError(f"Autopilot({profile.name}): dt_s must be > 0, got {dt_s!r}")
        wind = [float(v) for v in wind_ned_mps]
        if len(wind) != 3 or not all(map(math.isfinite, wind)):
            raise ValueError(f"Autopilot({profile.name}): wind_ned_mps must be finite (n, e, d), got {wind_ned_mps!r}")
        self.profile = profile
        self.dt_s = float(dt_s)
        g = dict(DEFAULT_GAINS)
        g.update(profile.gains)
        self.gains = MappingProxyType(g)  # read once, here: changing a gain means a new autopilot
        self.wind_ned_mps = tuple(wind)
        self._wind_e, self._wind_n = wind[1], wind[0]
        self._max_bank = profile.max_bank_rad
        self._max_pitch = profile.max_pitch_rad
        # The per-tick constants, computed once (the same float operations as per tick, so the same values).
        wl, wa = g["pos_wn_radps"], g["along_wn_radps"]
        self._k_acc = self.dt_s / (g["acc_tau_s"] + self.dt_s)
        self._kpl, self._kdl = wl * wl, 2.0 * g["pos_zeta"] * wl
        self._kpa, self._kda = wa * wa, 2.0 * g["along_zeta"] * wa
        self._slew = math.radians(g["bank_rate_max_dps"]) * self.dt_s
        # the gains step_floats reads every tick, in its order (a tuple unpacks faster than dict lookups)
        self._k = tuple(float(g[name]) for name in _TICK_GAINS)
        self._dbg: tuple = ()
        self.reset()

    @property
    def preview_s(self) -> float:
        """Lead (s) at which the caller samples the plan's acceleration for ``Reference.acc_ahead_mps2``."""
        return self.gains["preview_s"]

    def reset(self) -> None:
        """Forget integrators, filters and slew states; the next step re-initialises them from the aircraft."""
        self._init = False
        self._i_roll = 0.0
        self._i_bal = 0.0
        self._i_thr = 0.0
        self._i_lat = 0.0
        self._rudder0 = 0.0
        self._bank_cmd = 0.0
        self._v_prev = (0.0, 0.0)
        self._a_meas = (0.0, 0.0)
        self._dbg = ()

    @property
    def last_debug(self) -> dict[str, float]:
        """The intermediate commands of the last step (SI: rad, m/s, m/s^2); {} before the first step.
        Built on request: the run loop needs only :attr:`bank_cmd_rad`."""
        if not self._dbg:
            return {}
        (a_along, a_lat, tx, ty, nx, ny, am_along, am_lat, bank_cmd, pitch_cmd, hdot_cmd, e_h) = self._dbg
        return {
            "a_cmd_x_mps2": a_along * tx + a_lat * nx, "a_cmd_y_mps2": a_along * ty + a_lat * ny,
            "a_along_mps2": a_along, "a_lat_mps2": a_lat, "a_meas_along_mps2": am_along, "a_meas_lat_mps2": am_lat,
            "bank_cmd_rad": bank_cmd, "pitch_cmd_rad": pitch_cmd, "hdot_cmd_mps": hdot_cmd,
            "alt_err_m": e_h, "throttle_int": self._i_thr,
        }

    @property
    def bank_cmd_rad(self) -> float:
        """The bank command of the last step (rad); 0 before the first step."""
        return self._dbg[8] if self._dbg else 0.0

    def step(self, state: AircraftState, ref: Reference) -> ControlCommands:
        """One autopilot period: commands to hold until the next call."""
        # tolist(): one call to get Python floats (indexing numpy arrays element by element costs more).
        rpx, rpy, rpz = ref.pos_m.tolist()
        rvx, rvy, rvz = ref.vel_mps.tolist()
        ff = ref.acc_ahead_mps2 if ref.acc_ahead_mps2 is not None else ref.acc_mps2
        rax, ray, _ = ff.tolist()
        return self.step_floats(state, rpx, rpy, rpz, rvx, rvy, rvz, rax, ray)

    def step_floats(self, state: AircraftState, rpx: float, rpy: float, rpz: float, rvx: float, rvy: float,
                    rvz: float, rax: float, ray: float) -> ControlCommands:
        """:meth:`step` with the reference as Python floats: position (ENU, m; z the assigned height as in
        ``Reference.pos_m``), velocity (m/s) and the horizontal acceleration to feed forward (m/s^2, the
        plan's ``preview_s`` ahead). The run loop calls this every tick of every aircraft, so the gains are
        read into locals once and the limits are inline comparisons (each as :func:`_clip`)."""
        (amax, c, lat_acc_k, lat_acc_ki, roll_ki, roll_kp, roll_kd, yaw_kr, cmax, alt_kp, alt_guard, speed_weight,
         balance_ki, balance_kp, pitch_turn_ff, pitch_kp, pitch_kd, tlo, thi, thr_kp, thr_turn_ff, thr_ki) = self._k
        dt = self.dt_s
        px, py, _ = state.pos_enu_m.tolist()
        vx, vy, vz = state.vel_enu_mps.tolist()
        phi, theta = state.roll_rad, state.pitch_rad
        va = max(state.airspeed_mps, 1.0)
        cphi = math.cos(phi)
        load = 1.0 / max(cphi, 0.3) - 1.0  # extra load factor in a bank
        max_bank, max_pitch = self._max_bank, self._max_pitch

        if not self._init:
            # Bumpless start: integrators take the trimmed values the aircraft already has.
            self._i_thr = state.throttle_norm
            self._i_bal = theta - math.asin(_clip(vz / va, -1.0, 1.0))  # the trim angle of attack
            self._bank_cmd = phi
            # The trim leaves aileron and rudder offsets (propeller torque and slipstream): keep them.
            self._i_roll = _clip(state.aileron_norm, -0.3, 0.3)
            self._rudder0 = state.rudder_norm
            self._v_prev = (vx, vy)
            self._init = True

        # -- measured ground acceleration: filtered difference of the ground velocity --------------------
        k = self._k_acc
        amx0, amy0 = self._a_meas
        vpx, vpy = self._v_prev
        amx = amx0 + k * ((vx - vpx) / dt - amx0)
        amy = amy0 + k * ((vy - vpy) / dt - amy0)
        self._a_meas = (amx, amy)
        self._v_prev = (vx, vy)

        # -- the air track: ground velocity less the steady wind ------------------------------------------
        ux, uy = vx - self._wind_e, vy - self._wind_n
        vah = math.hypot(ux, uy)
        if vah > 1.0:
            tx, ty = ux / vah, uy / vah
        else:  # no usable air track: use the heading
            tx, ty = math.sin(state.yaw_rad), math.cos(state.yaw_rad)
        nx, ny = ty, -tx  # to the right of the track

        # -- horizontal command: feed-forward + PD on the tracking error ---------------------------------
        ex, ey = rpx - px, rpy - py
        evx, evy = rvx - vx, rvy - vy
        kpl, kdl, kpa, kda = self._kpl, self._kdl, self._kpa, self._kda
        a_along = rax * tx + ray * ty + kpa * (ex * tx + ey * ty) + kda * (evx * tx + evy * ty)
        a_lat = rax * nx + ray * ny + kpl * (ex * nx + ey * ny) + kdl * (evx * nx + evy * ny)
        amag = math.hypot(a_along, a_lat)
        if amag > amax:
            a_along, a_lat = a_along * amax / amag, a_lat * amax / amag
        # The along-track command stays near what thrust can sustain: beyond it the elevator would only
        # trade height for a speed error the plan will not ask of the aircraft (large offsets, recoveries).
        a_along = -c if a_along < -c else c if a_along > c else a_along
        am_along = amx * tx + amy * ty
        am_lat = amx * nx + amy * ny

        # -- lateral: acceleration -> bank -> aileron ------------------------------------------------------
        e_lat = a_lat - am_lat
        bank_raw = math.atan((a_lat + lat_acc_k * e_lat + self._i_lat) / G0_MPS2)
        bank_target = -max_bank if bank_raw < -max_bank else max_bank if bank_raw > max_bank else bank_raw
        # Anti-windup: the lateral integral stops while the bank limit holds it back.
        if not ((bank_raw >= max_bank and e_lat > 0) or (bank_raw <= -max_bank and e_lat < 0)):
            i_lat = self._i_lat + lat_acc_ki * e_lat * dt
            self._i_lat = -_LAT_INT_MAX_MPS2 if i_lat < -_LAT_INT_MAX_MPS2 else (
                _LAT_INT_MAX_MPS2 if i_lat > _LAT_INT_MAX_MPS2 else i_lat)
        slew = self._slew
        d_bank = bank_target - self._bank_cmd
        self._bank_cmd += -slew if d_bank < -slew else slew if d_bank > slew else d_bank
        bank_cmd = self._bank_cmd
        e_phi = bank_cmd - phi
        i_roll = self._i_roll + roll_ki * e_phi * dt
        self._i_roll = i_roll = -0.3 if i_roll < -0.3 else 0.3 if i_roll > 0.3 else i_roll  # aileron units
        aileron = roll_kp * e_phi - roll_kd * state.p_radps + i_roll

        # -- turn coordination: yaw rate to the coordinated value -------------------------------------------
        sphi = math.sin(phi)
        r_coord = G0_MPS2 / va * sphi
        rudder = self._rudder0 + yaw_kr * (state.r_radps - r_coord)

        # -- energy: flight-path angle and along-track acceleration ---------------------------------------
        e_h = rpz - state.agl_m
        hdot_cmd = rvz + alt_kp * e_h
        hdot_cmd = -cmax if hdot_cmd < -cmax else cmax if hdot_cmd > cmax else hdot_cmd
        s_gam = hdot_cmd / va
        gamma_cmd = math.asin(-0.5 if s_gam < -0.5 else 0.5 if s_gam > 0.5 else s_gam)
        s_gam = vz / va
        gamma = math.asin(-1.0 if s_gam < -1.0 else 1.0 if s_gam > 1.0 else s_gam)
        e_gamma = gamma_cmd - gamma  # rad
        e_acc = (a_along - am_along) / G0_MPS2  # rad-equivalent: the flight-path change that gives it
        # Height guard: beyond alt_guard_m of height error the elevator's speed share fades out, reaching 0
        # (plain altitude hold) at twice the guard, so trading height for speed stays bounded.
        share = 2.0 - abs(e_h) / alt_guard
        s = speed_weight * (0.0 if share < 0.0 else 1.0 if share > 1.0 else share)

        # elevator: the balance between height and speed
        e_bal = (1.0 - s) * e_gamma - s * e_acc
        i_bal = self._i_bal + balance_ki * e_bal * dt
        self._i_bal = i_bal = -max_pitch if i_bal < -max_pitch else max_pitch if i_bal > max_pitch else i_bal
        pitch_cmd = (1.0 - s) * gamma_cmd + i_bal + balance_kp * e_bal + pitch_turn_ff * load
        pitch_cmd = -max_pitch if pitch_cmd < -max_pitch else max_pitch if pitch_cmd > max_pitch else pitch_cmd
        q_turn = G0_MPS2 / va * sphi * math.tan(phi) if cphi > 0.3 else 0.0
        # Nose-down positive: more pitch wanted -> negative elevator.
        elevator = -(pitch_kp * (pitch_cmd - theta) - pitch_kd * (state.q_radps - q_turn))

        # throttle: the total energy rate
        e_energy = G0_MPS2 * (e_gamma + e_acc)  # m/s^2 of specific energy rate over airspeed
        throttle_raw = self._i_thr + thr_kp * e_energy + thr_turn_ff * load
        throttle = tlo if throttle_raw < tlo else thi if throttle_raw > thi else throttle_raw
        # Anti-windup: integrate only while not pushing further into a saturated limit.
        if not ((throttle_raw >= thi and e_energy > 0) or (throttle_raw <= tlo and e_energy < 0)):
            i_thr = self._i_thr + thr_ki * e_energy * dt
            self._i_thr = tlo if i_thr < tlo else thi if i_thr > thi else i_thr

        self._dbg = (a_along, a_lat, tx, ty, nx, ny, am_along, am_lat, bank_cmd, pitch_cmd, hdot_cmd, e_h)
        # positional: a frozen dataclass's keyword construction costs a third more, every tick
        return ControlCommands(
            -1.0 if aileron < -1.0 else 1.0 if aileron > 1.0 else aileron,  # aileron
            -1.0 if elevator < -1.0 else 1.0 if elevator > 1.0 else elevator,  # elevator
            -1.0 if rudder < -1.0 else 1.0 if rudder > 1.0 else rudder,  # rudder
            throttle,
        )
