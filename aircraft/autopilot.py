"""Inner autopilot: track a planned (position, velocity, acceleration) reference with a fixed-wing aircraft.

Structure (every call of :meth:`Autopilot.step`, at the autopilot rate):

* Horizontal: a_cmd = a_ref + wn^2 (r_ref - r) + 2 zeta wn (v_ref - v), the planned acceleration fed
  forward plus PD feedback on the tracking error (ENU, ground frame), capped at acc_cmd_max_mps2,
  resolved along the ground track (unit t = v / |v|) and across it, each with its own (wn, zeta):
  - lateral part -> bank: a coordinated turn at true airspeed V_a and ground speed V_g gives a ground-frame
    lateral acceleration V_g g tan(phi) / V_a, so phi_cmd = atan(a_lat V_a / (g V_g)), limited to
    max_bank and slew-limited; bank -> aileron by PID on bank with roll-rate damping;
  - along-track part -> throttle: PI on the along-track acceleration command (the integral absorbs the
    trim throttle, drag and wind), plus a feed-forward of the extra induced drag in a bank.
* Vertical: altitude hold through pitch and elevator: climb-rate command from the altitude error
  (plus the reference's climb rate), pitch command = flight-path angle + PI on the climb-rate error
  + load-factor feed-forward in turns, limited to max_pitch; pitch -> elevator by PD with the
  coordinated-turn pitch rate removed from the damping term.
* Turn coordination: rudder drives the body yaw rate to the coordinated value (g / V_a) sin(phi).

Altitude: ``ref.pos_m[2]`` is the assigned height above the local frame's origin level, i.e. altitude MSL
minus the origin's ground elevation (ENU z of the assigned altitude at the origin). It is compared with
``state.agl_m``, the height above the flat terrain, which is that same datum everywhere; ENU z itself
departs from it with range by the Earth's curvature (d^2 / 2R, ~8 m at 10 km). ``ref.vel_mps[2]`` is the
commanded climb rate (m/s), compared with the ENU vertical velocity. Sign conventions are JSBSim's: positive elevator = nose down, positive aileron
= right roll, positive rudder = nose left.

Pure Python floats on purpose: the loop runs 5 aircraft x 40 Hz and numpy's per-call overhead on 2-vectors
would dominate.
"""
from __future__ import annotations

import math

from aircraft.profile import G0_MPS2, GAIN_NAMES, Profile
from aircraft.state import AircraftState, ControlCommands, Reference

# Defaults tuned on c172p; a profile's ``gains`` override any of them (names: aircraft.profile.GAIN_NAMES).
# The along-track gains are low on purpose: the propeller's rpm lags the throttle by ~1.5 s, and a
# throttle loop with a crossover above ~1/1.5 rad/s settles into a 6-s bang-bang limit cycle (idle <->
# full throttle, +-1 m/s) even in straight flight at constant speed.
DEFAULT_GAINS: dict[str, float] = {
    "pos_wn_radps": 0.5,
    "pos_zeta": 0.9,
    "along_wn_radps": 0.3,
    "along_zeta": 1.0,
    "acc_cmd_max_mps2": 8.0,
    "roll_kp": 1.2,
    "roll_kd": 0.25,
    "roll_ki": 0.2,
    "bank_rate_max_dps": 20.0,
    "yaw_kr": 2.0,
    "alt_kp": 0.4,
    "climb_max_mps": 4.0,
    "hdot_kp": 1.0,
    "hdot_ki": 0.3,
    "pitch_turn_ff": 0.06,
    "pitch_kp": 2.0,
    "pitch_kd": 0.6,
    "speed_tau_s": 1.0,
    "thr_kp": 0.3,
    "thr_ki": 0.03,
    "thr_turn_ff": 0.3,
    "throttle_min": 0.0,
    "throttle_max": 1.0,
}
assert set(DEFAULT_GAINS) == set(GAIN_NAMES), "gain names out of sync with aircraft.profile.GAIN_NAMES"


def _clip(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


class Autopilot:
    """Tracks a :class:`Reference` for one aircraft.

    profile: the airframe (limits and gains). dt_s: the autopilot period (s), the time between calls.
    ``last_debug`` holds the intermediate commands of the last step (SI: rad, m/s, m/s^2).
    """

    def __init__(self, profile: Profile, dt_s: float) -> None:
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise ValueError(f"Autopilot({profile.name}): dt_s must be > 0, got {dt_s!r}")
        self.profile = profile
        self.dt_s = float(dt_s)
        g = dict(DEFAULT_GAINS)
        g.update(profile.gains)
        self.gains = g
        self._max_bank = profile.max_bank_rad
        self._max_pitch = profile.max_pitch_rad
        self.last_debug: dict[str, float] = {}
        self.reset()

    def reset(self) -> None:
        """Forget integrators and slew states; the next step re-initialises them from the aircraft."""
        self._init = False
        self._i_roll = 0.0
        self._i_hdot = 0.0
        self._i_thr = 0.0
        self._rudder0 = 0.0
        self._bank_cmd = 0.0
        self.last_debug = {}

    def step(self, state: AircraftState, ref: Reference) -> ControlCommands:
        """One autopilot period: commands to hold until the next call."""
        g = self.gains
        dt = self.dt_s
        # tolist(): one call to get Python floats (indexing numpy arrays element by element costs more).
        rpx, rpy, rpz = ref.pos_m.tolist()
        rvx, rvy, rvz = ref.vel_mps.tolist()
        rax, ray, _ = ref.acc_mps2.tolist()
        px, py, _ = state.pos_enu_m.tolist()
        vx, vy, vz = state.vel_enu_mps.tolist()
        phi, theta = state.roll_rad, state.pitch_rad
        va = max(state.airspeed_mps, 1.0)
        vg = math.hypot(vx, vy)
        cphi = math.cos(phi)
        load = 1.0 / max(cphi, 0.3) - 1.0  # extra load factor in a bank

        if not self._init:
            # Bumpless start: integrators take the trimmed values the aircraft already has.
            self._i_thr = state.throttle_norm
            self._i_hdot = theta - math.asin(_clip(vz / va, -1.0, 1.0))
            self._bank_cmd = phi
            # The trim leaves aileron and rudder offsets (propeller torque and slipstream): keep them.
            self._i_roll = _clip(state.aileron_norm, -0.3, 0.3)
            self._rudder0 = state.rudder_norm
            self._init = True

        # -- horizontal tracking: feed-forward + PD on the tracking error ----------------------------------
        # Lateral and along-track channels get their own PD gains: the throttle path is slower than bank.
        if vg > 1.0:
            tx, ty = vx / vg, vy / vg
        else:  # no usable ground track: use the heading
            tx, ty = math.sin(state.yaw_rad), math.cos(state.yaw_rad)
        ex, ey = rpx - px, rpy - py
        evx, evy = rvx - vx, rvy - vy
        wl, wa = g["pos_wn_radps"], g["along_wn_radps"]
        kpl, kdl = wl * wl, 2.0 * g["pos_zeta"] * wl
        kpa, kda = wa * wa, 2.0 * g["along_zeta"] * wa
        a_along = rax * tx + ray * ty + kpa * (ex * tx + ey * ty) + kda * (evx * tx + evy * ty)
        a_lat = rax * ty - ray * tx + kpl * (ex * ty - ey * tx) + kdl * (evx * ty - evy * tx)  # + right
        amag = math.hypot(a_along, a_lat)
        amax = g["acc_cmd_max_mps2"]
        if amag > amax:
            a_along, a_lat = a_along * amax / amag, a_lat * amax / amag
        ax, ay = a_along * tx + a_lat * ty, a_along * ty - a_lat * tx

        # -- lateral: acceleration -> bank -> aileron ------------------------------------------------------
        bank_target = math.atan(a_lat * va / (G0_MPS2 * max(vg, 0.5 * va)))
        bank_target = _clip(bank_target, -self._max_bank, self._max_bank)
        slew = math.radians(g["bank_rate_max_dps"]) * dt
        self._bank_cmd += _clip(bank_target - self._bank_cmd, -slew, slew)
        bank_cmd = self._bank_cmd
        e_phi = bank_cmd - phi
        self._i_roll = _clip(self._i_roll + g["roll_ki"] * e_phi * dt, -0.3, 0.3)  # aileron units
        aileron = g["roll_kp"] * e_phi - g["roll_kd"] * state.p_radps + self._i_roll

        # -- turn coordination: yaw rate to the coordinated value -------------------------------------------
        r_coord = G0_MPS2 / va * math.sin(phi)
        rudder = self._rudder0 + g["yaw_kr"] * (state.r_radps - r_coord)

        # -- vertical: altitude -> climb rate -> pitch -> elevator -----------------------------------------
        e_h = rpz - state.agl_m
        cmax = g["climb_max_mps"]
        hdot_cmd = _clip(rvz + g["alt_kp"] * e_h, -cmax, cmax)
        e_hdot = (hdot_cmd - vz) / va
        gamma_cmd = math.asin(_clip(hdot_cmd / va, -0.5, 0.5))
        self._i_hdot = _clip(self._i_hdot + g["hdot_ki"] * e_hdot * dt, -self._max_pitch, self._max_pitch)
        pitch_cmd = gamma_cmd + self._i_hdot + g["hdot_kp"] * e_hdot + g["pitch_turn_ff"] * load
        pitch_cmd = _clip(pitch_cmd, -self._max_pitch, self._max_pitch)
        q_turn = G0_MPS2 / va * math.sin(phi) * math.tan(phi) if cphi > 0.3 else 0.0
        # Nose-down positive: more pitch wanted -> negative elevator.
        elevator = -(g["pitch_kp"] * (pitch_cmd - theta) - g["pitch_kd"] * (state.q_radps - q_turn))

        # -- along-track: acceleration -> throttle ---------------------------------------------------------
        tlo, thi = g["throttle_min"], g["throttle_max"]
        u_thr = g["speed_tau_s"] * a_along
        throttle_raw = self._i_thr + g["thr_kp"] * u_thr + g["thr_turn_ff"] * load
        throttle = _clip(throttle_raw, tlo, thi)
        # Anti-windup: integrate only while not pushing further into a saturated limit.
        if not ((throttle_raw >= thi and u_thr > 0) or (throttle_raw <= tlo and u_thr < 0)):
            self._i_thr = _clip(self._i_thr + g["thr_ki"] * u_thr * dt, tlo, thi)

        self.last_debug = {
            "a_cmd_x_mps2": ax, "a_cmd_y_mps2": ay, "a_along_mps2": a_along, "a_lat_mps2": a_lat,
            "bank_cmd_rad": bank_cmd, "pitch_cmd_rad": pitch_cmd, "hdot_cmd_mps": hdot_cmd,
            "alt_err_m": e_h, "throttle_int": self._i_thr,
        }
        return ControlCommands(
            aileron=_clip(aileron, -1.0, 1.0),
            elevator=_clip(elevator, -1.0, 1.0),
            rudder=_clip(rudder, -1.0, 1.0),
            throttle=throttle,
        )
