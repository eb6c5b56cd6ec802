<?xml version="1.0"?>
<!--
  The harness's MAVLink 2 dialect: common.xml plus one message for DMPC plan exchange.

  Why a message of our own: the plan a DMPC vehicle publishes is a sampled ZOH trajectory (N+1 samples of
  position and velocity, N accelerations, a time base and a planned arrival step). The standard
  candidates do not carry it honestly: TRAJECTORY_REPRESENTATION_WAYPOINTS (332) holds 5 points, has no plan
  id, chunk index, sample period or arrival step, and common.xml marks it deprecated ("not used in current
  flight stacks"); the mission protocol needs a handshake per item, far too slow for a 5 s re-plan; a burst
  of SET_POSITION_TARGET_LOCAL_NED (one per sample) has no plan id either and overloads time_boot_ms.
  So the setpoint goes down as the standard SET_POSITION_TARGET_LOCAL_NED, and the full plan as
  HARNESS_PLAN_CHUNK, 4 samples per message (213-byte payload, within MAVLink 2's 255). Every value is an
  IEEE double, so the plan the others hear and the vehicle flies is the plan made, bit for bit: DMPC's
  coupling argument needs each vehicle to continue exactly the plan the others planned against, and the
  checks hold plans to 1e-6 of L; float32 positions are off by up to 1 mm at 25 km from the origin (8 mm at
  200 km), velocities by 2e-6 m/s, which over a route's continuation is more than that.
  Id 42950: outside every range used by the dialects that ship with pymavlink.
-->
<mavlink>
  <include>common.xml</include>
  <version>3</version>
  <dialect>0</dialect>
  <messages>
    <message id="42950" name="HARNESS_PLAN_CHUNK">
      <description>One chunk of a vehicle's planned trajectory (local frame ENU: x east, y north, m). Ground to vehicle: the plan to fly. Vehicle to ground: the plan the vehicle is flying (the plan exchange DMPC needs).</description>
      <field type="uint64_t" name="t0_usec" units="us">Time of sample 0 (time since system boot of the vehicle, the simulation clock).</field>
      <field type="uint32_t" name="dt_usec" units="us">Sample period.</field>
      <field type="uint16_t" name="plan_id">Plan sequence number of the vehicle whose plan this is (wraps at 65536).</field>
      <field type="uint8_t" name="target_system">System ID of the receiver (0: broadcast).</field>
      <field type="uint8_t" name="target_component">Component ID of the receiver (0: broadcast).</field>
      <field type="uint8_t" name="plan_system">System ID of the vehicle whose plan this is.</field>
      <field type="uint8_t" name="n_samples">Number of position samples in the whole plan (N+1).</field>
      <field type="uint8_t" name="first_sample">Index of this chunk's first sample.</field>
      <field type="uint8_t" name="n_valid">Samples valid in this chunk (1..4).</field>
      <field type="uint8_t" name="arrival_step">Planned arrival sample, 255: the plan does not reach the goal.</field>
      <field type="double[4]" name="x" units="m">East position.</field>
      <field type="double[4]" name="y" units="m">North position.</field>
      <field type="double[4]" name="vx" units="m/s">East velocity.</field>
      <field type="double[4]" name="vy" units="m/s">North velocity.</field>
      <field type="double[4]" name="ax" units="m/s/s">East acceleration held over [t_j, t_j+1) (0 for the last sample).</field>
      <field type="double[4]" name="ay" units="m/s/s">North acceleration held over [t_j, t_j+1) (0 for the last sample).</field>
    </message>
  </messages>
</mavlink>
