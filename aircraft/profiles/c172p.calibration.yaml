# Written by `harness calibrate` (one entry per set of conditions; the command line of each is in
# its `command`). Copy the recommended values you adopt into the profile with their rationale.
calibrations:
  T5_sev0_ws0_wind0_0_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0172677
        p50: 0.00238398
        p90: 0.00988741
        p95: 0.0114733
        p99: 0.0142236
      w_x:
        max: 0.0172677
        p50: 0.00164064
        p90: 0.00974035
        p95: 0.0114733
        p99: 0.0142236
      w_y:
        max: 0.0104752
        p50: 0.00150902
        p90: 0.00542656
        p95: 0.00652048
        p99: 0.00765152
      w_along:
        max: 0.0172675
        p50: 0.00109991
        p90: 0.00950683
        p95: 0.0113591
        p99: 0.0146295
      w_lateral:
        max: 0.0101349
        p50: 0.00195626
        p90: 0.00517089
        p95: 0.00654834
        p99: 0.00834535
      w_max_by_manoeuvre:
        straight: 0.00307549
        turn at cruise: 0.00279078
        speed change: 0.0172677
        turn at v_min: 0.0114934
        turn at v_max: 0.00690184
        reversal every 2 steps: 0.0129825
        reversal every step: 0.0058778
        turn + speed change: 0.0127247
        random at the force bound: 0.017115
        random inside the force bound: 0.0102593
      worst_step:
        k: 86
        manoeuvre: speed change
        w:
        - -0.0172677
        - 0.000951882
        u:
        - 0.78
        - 0.000202388
      envelope:
        max_alt_dev_m: 7.92108
        min_airspeed_mps: 43.9446
        max_airspeed_mps: 56.0806
        max_bank_deg: 9.35757
        max_pitch_deg: 9.77707
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0172677
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.695147
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3383.82
  T5_sev0_ws0_wind0_0_Fprofile_v44-56_seed1_replan:
    command: harness calibrate c172p --seed 1 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 1
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0172677
        p50: 0.00245838
        p90: 0.00888126
        p95: 0.0111737
        p99: 0.0141584
      w_x:
        max: 0.0172677
        p50: 0.0017283
        p90: 0.00888126
        p95: 0.0111737
        p99: 0.0141584
      w_y:
        max: 0.00928602
        p50: 0.00163527
        p90: 0.00508676
        p95: 0.00658129
        p99: 0.00796132
      w_along:
        max: 0.0172675
        p50: 0.00110252
        p90: 0.00876736
        p95: 0.0110694
        p99: 0.0153674
      w_lateral:
        max: 0.00868973
        p50: 0.00206672
        p90: 0.00521027
        p95: 0.00603943
        p99: 0.007857
      w_max_by_manoeuvre:
        straight: 0.00307549
        turn at cruise: 0.00279078
        speed change: 0.0172677
        turn at v_min: 0.0114934
        turn at v_max: 0.00690184
        reversal every 2 steps: 0.0129825
        reversal every step: 0.0058778
        turn + speed change: 0.0127247
        random at the force bound: 0.0142339
        random inside the force bound: 0.0131722
      worst_step:
        k: 86
        manoeuvre: speed change
        w:
        - -0.0172677
        - 0.000951882
        u:
        - 0.78
        - 0.000202388
      envelope:
        max_alt_dev_m: 7.92108
        min_airspeed_mps: 43.9462
        max_airspeed_mps: 56.011
        max_bank_deg: 12.3464
        max_pitch_deg: 9.62257
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0172677
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.695147
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3383.82
  T5_sev0_ws0_wind0_0_Fprofile_v44-56_seed2_replan:
    command: harness calibrate c172p --seed 2 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 2
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0172677
        p50: 0.00248308
        p90: 0.0103966
        p95: 0.012203
        p99: 0.0153624
      w_x:
        max: 0.0172677
        p50: 0.00170456
        p90: 0.00931034
        p95: 0.0120995
        p99: 0.0153624
      w_y:
        max: 0.0131838
        p50: 0.00173862
        p90: 0.0058778
        p95: 0.00753762
        p99: 0.0109438
      w_along:
        max: 0.0172675
        p50: 0.00110252
        p90: 0.0102061
        p95: 0.0124793
        p99: 0.015368
      w_lateral:
        max: 0.0112678
        p50: 0.00200534
        p90: 0.00572506
        p95: 0.0067116
        p99: 0.00987177
      w_max_by_manoeuvre:
        straight: 0.00307549
        turn at cruise: 0.00279078
        speed change: 0.0172677
        turn at v_min: 0.0114934
        turn at v_max: 0.00690184
        reversal every 2 steps: 0.0129825
        reversal every step: 0.0058778
        turn + speed change: 0.0127247
        random at the force bound: 0.0166823
        random inside the force bound: 0.0107758
      worst_step:
        k: 86
        manoeuvre: speed change
        w:
        - -0.0172677
        - 0.000951882
        u:
        - 0.78
        - 0.000202388
      envelope:
        max_alt_dev_m: 8.28364
        min_airspeed_mps: 43.9462
        max_airspeed_mps: 56.0026
        max_bank_deg: 11.8259
        max_pitch_deg: 9.79442
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0172677
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.695147
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3383.82
  T5_sev0_ws0_wind5_-8_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --wind-north 5 --wind-east -8 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 5.0
      - -8.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0173593
        p50: 0.00235829
        p90: 0.00980573
        p95: 0.0114022
        p99: 0.0142395
      w_x:
        max: 0.0173593
        p50: 0.00165152
        p90: 0.00970582
        p95: 0.0114022
        p99: 0.0142395
      w_y:
        max: 0.0105331
        p50: 0.00151804
        p90: 0.00542598
        p95: 0.00666944
        p99: 0.00767811
      w_along:
        max: 0.0171657
        p50: 0.00117733
        p90: 0.00945009
        p95: 0.0112667
        p99: 0.0145534
      w_lateral:
        max: 0.00957702
        p50: 0.00195025
        p90: 0.00514774
        p95: 0.00639734
        p99: 0.00781622
      w_max_by_manoeuvre:
        straight: 0.00309576
        turn at cruise: 0.00284872
        speed change: 0.0173593
        turn at v_min: 0.011466
        turn at v_max: 0.00687787
        reversal every 2 steps: 0.0128031
        reversal every step: 0.00590731
        turn + speed change: 0.0129041
        random at the force bound: 0.0171788
        random inside the force bound: 0.0102833
      worst_step:
        k: 86
        manoeuvre: speed change
        w:
        - -0.0173593
        - 0.00104747
        u:
        - 0.78
        - 0.000263365
      envelope:
        max_alt_dev_m: 7.80624
        min_airspeed_mps: 43.9555
        max_airspeed_mps: 56.1049
        max_bank_deg: 9.30788
        max_pitch_deg: 9.81964
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0173593
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.695147
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3383.82
  T5_sev1_ws3_wind0_0_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --turbulence 1 --windspeed 3 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 1
      turbulence_windspeed_20ft_mps: 3.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0190516
        p50: 0.00511675
        p90: 0.010257
        p95: 0.0122134
        p99: 0.0164171
      w_x:
        max: 0.0190516
        p50: 0.00342917
        p90: 0.0102171
        p95: 0.0122134
        p99: 0.0164171
      w_y:
        max: 0.0118176
        p50: 0.0030715
        p90: 0.00741938
        p95: 0.00858309
        p99: 0.0105785
      w_along:
        max: 0.0197411
        p50: 0.00414417
        p90: 0.0106342
        p95: 0.0120659
        p99: 0.0157314
      w_lateral:
        max: 0.0115589
        p50: 0.00269787
        p90: 0.00689638
        p95: 0.00853779
        p99: 0.0109791
      w_max_by_manoeuvre:
        straight: 0.00733848
        turn at cruise: 0.0118176
        speed change: 0.0119869
        turn at v_min: 0.0188265
        turn at v_max: 0.0120731
        reversal every 2 steps: 0.0162058
        reversal every step: 0.0145562
        turn + speed change: 0.0119745
        random at the force bound: 0.0190516
        random inside the force bound: 0.0132283
      worst_step:
        k: 162
        manoeuvre: random at the force bound
        w:
        - 0.0190516
        - 0.0107251
        u:
        - 0.765065
        - 0.149439
      envelope:
        max_alt_dev_m: 9.55468
        min_airspeed_mps: 42.5973
        max_airspeed_mps: 57.5429
        max_bank_deg: 9.24467
        max_pitch_deg: 10.2109
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0190516
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.695147
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3383.82
  T5_sev1_ws3_wind0_0_Fprofile_v44-56_seed1_replan:
    command: harness calibrate c172p --turbulence 1 --windspeed 3 --seed 1 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 1
      turbulence_windspeed_20ft_mps: 3.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 1
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0226996
        p50: 0.00493781
        p90: 0.0107252
        p95: 0.0134559
        p99: 0.0191426
      w_x:
        max: 0.0226996
        p50: 0.00319965
        p90: 0.0107252
        p95: 0.0134559
        p99: 0.0191426
      w_y:
        max: 0.012503
        p50: 0.00293389
        p90: 0.0070248
        p95: 0.00926686
        p99: 0.0101299
      w_along:
        max: 0.0226816
        p50: 0.00363722
        p90: 0.0108413
        p95: 0.0136491
        p99: 0.0188436
      w_lateral:
        max: 0.0124377
        p50: 0.00267401
        p90: 0.00685272
        p95: 0.0080786
        p99: 0.0102009
      w_max_by_manoeuvre:
        straight: 0.00800785
        turn at cruise: 0.0102786
        speed change: 0.0184584
        turn at v_min: 0.0198267
        turn at v_max: 0.00994767
        reversal every 2 steps: 0.0101643
        reversal every step: 0.0101934
        turn + speed change: 0.0226996
        random at the force bound: 0.015596
        random inside the force bound: 0.0176737
      worst_step:
        k: 158
        manoeuvre: turn + speed change
        w:
        - -0.0226996
        - 0.000261855
        u:
        - 0.50739
        - -0.578491
      envelope:
        max_alt_dev_m: 9.05656
        min_airspeed_mps: 42.6131
        max_airspeed_mps: 57.4431
        max_bank_deg: 11.8402
        max_pitch_deg: 9.69997
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.025
      quantile: 1.0
      w_at_quantile_mps2: 0.0226996
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.106066
      force_left_mps2: 0.673934
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3490.33
  T5_sev1_ws3_wind0_0_Fprofile_v44-56_seed2_replan:
    command: harness calibrate c172p --turbulence 1 --windspeed 3 --seed 2 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 1
      turbulence_windspeed_20ft_mps: 3.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 2
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.021203
        p50: 0.00503932
        p90: 0.0117734
        p95: 0.0137466
        p99: 0.019536
      w_x:
        max: 0.021203
        p50: 0.00346096
        p90: 0.0103797
        p95: 0.0132036
        p99: 0.019536
      w_y:
        max: 0.0164521
        p50: 0.00324806
        p90: 0.00854957
        p95: 0.0102713
        p99: 0.0144995
      w_along:
        max: 0.0228022
        p50: 0.00355482
        p90: 0.0112466
        p95: 0.0139368
        p99: 0.0206253
      w_lateral:
        max: 0.0154405
        p50: 0.00259059
        p90: 0.00686516
        p95: 0.0092182
        p99: 0.0124785
      w_max_by_manoeuvre:
        straight: 0.00649892
        turn at cruise: 0.013102
        speed change: 0.0190841
        turn at v_min: 0.014472
        turn at v_max: 0.0107568
        reversal every 2 steps: 0.021203
        reversal every step: 0.0102414
        turn + speed change: 0.0134279
        random at the force bound: 0.019988
        random inside the force bound: 0.0168241
      worst_step:
        k: 138
        manoeuvre: reversal every 2 steps
        w:
        - 0.021203
        - 0.00637124
        u:
        - -0.031843
        - -0.777406
      envelope:
        max_alt_dev_m: 10.3051
        min_airspeed_mps: 42.9148
        max_airspeed_mps: 57.7405
        max_bank_deg: 11.8353
        max_pitch_deg: 9.55921
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.025
      quantile: 1.0
      w_at_quantile_mps2: 0.021203
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.106066
      force_left_mps2: 0.673934
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3490.33
  T5_sev2_ws5_wind0_3_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --turbulence 2 --windspeed 5 --wind-east 3 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 2
      turbulence_windspeed_20ft_mps: 5.0
      wind_ned_mps:
      - 0.0
      - 3.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0294331
        p50: 0.00779153
        p90: 0.017316
        p95: 0.0189615
        p99: 0.0254844
      w_x:
        max: 0.0294331
        p50: 0.00497286
        p90: 0.0161958
        p95: 0.0178983
        p99: 0.0254844
      w_y:
        max: 0.0206527
        p50: 0.00468261
        p90: 0.0126516
        p95: 0.0151382
        p99: 0.0188154
      w_along:
        max: 0.0297774
        p50: 0.00608927
        p90: 0.015722
        p95: 0.017418
        p99: 0.0252204
      w_lateral:
        max: 0.0191762
        p50: 0.00420827
        p90: 0.010924
        p95: 0.0133425
        p99: 0.018853
      w_max_by_manoeuvre:
        straight: 0.016269
        turn at cruise: 0.0222566
        speed change: 0.017339
        turn at v_min: 0.0187441
        turn at v_max: 0.0206527
        reversal every 2 steps: 0.0201531
        reversal every step: 0.0210389
        turn + speed change: 0.0162847
        random at the force bound: 0.0294331
        random inside the force bound: 0.0261021
      worst_step:
        k: 162
        manoeuvre: random at the force bound
        w:
        - 0.0294331
        - 0.00846884
        u:
        - 0.768106
        - 0.132931
      envelope:
        max_alt_dev_m: 12.6251
        min_airspeed_mps: 40.9008
        max_airspeed_mps: 59.2837
        max_bank_deg: 9.80255
        max_pitch_deg: 10.6825
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.03
      quantile: 1.0
      w_at_quantile_mps2: 0.0294331
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.127279
      force_left_mps2: 0.652721
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3603.76
  T5_sev2_ws5_wind0_3_Fprofile_v44-56_seed1_replan:
    command: harness calibrate c172p --turbulence 2 --windspeed 5 --wind-east 3 --seed 1 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 2
      turbulence_windspeed_20ft_mps: 5.0
      wind_ned_mps:
      - 0.0
      - 3.0
      - 0.0
      seed: 1
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0381102
        p50: 0.00834242
        p90: 0.0163939
        p95: 0.0204607
        p99: 0.0291466
      w_x:
        max: 0.0381102
        p50: 0.00597959
        p90: 0.0145442
        p95: 0.0199404
        p99: 0.0276607
      w_y:
        max: 0.0294435
        p50: 0.00478723
        p90: 0.0114694
        p95: 0.014317
        p99: 0.0183669
      w_along:
        max: 0.038244
        p50: 0.00680384
        p90: 0.0152278
        p95: 0.0209002
        p99: 0.0297605
      w_lateral:
        max: 0.0189596
        p50: 0.004002
        p90: 0.0111277
        p95: 0.0131173
        p99: 0.0159641
      w_max_by_manoeuvre:
        straight: 0.0176755
        turn at cruise: 0.0194141
        speed change: 0.0201771
        turn at v_min: 0.0294435
        turn at v_max: 0.0207443
        reversal every 2 steps: 0.0145978
        reversal every step: 0.0197038
        turn + speed change: 0.0381102
        random at the force bound: 0.0331264
        random inside the force bound: 0.0288497
      worst_step:
        k: 158
        manoeuvre: turn + speed change
        w:
        - -0.0381102
        - 0.00372035
        u:
        - 0.508871
        - -0.577163
      envelope:
        max_alt_dev_m: 14.9543
        min_airspeed_mps: 41.3983
        max_airspeed_mps: 58.8639
        max_bank_deg: 9.75556
        max_pitch_deg: 10.4254
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.04
      quantile: 1.0
      w_at_quantile_mps2: 0.0381102
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.169706
      force_left_mps2: 0.610294
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3854.29
  T5_sev2_ws5_wind0_3_Fprofile_v44-56_seed2_replan:
    command: harness calibrate c172p --turbulence 2 --windspeed 5 --wind-east 3 --seed 2 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 2
      turbulence_windspeed_20ft_mps: 5.0
      wind_ned_mps:
      - 0.0
      - 3.0
      - 0.0
      seed: 2
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0260099
        p50: 0.00753242
        p90: 0.0157182
        p95: 0.0204047
        p99: 0.0246021
      w_x:
        max: 0.0260099
        p50: 0.00491487
        p90: 0.0134596
        p95: 0.0173805
        p99: 0.0231745
      w_y:
        max: 0.0251579
        p50: 0.00499323
        p90: 0.0121484
        p95: 0.0144153
        p99: 0.022414
      w_along:
        max: 0.0287732
        p50: 0.00572898
        p90: 0.015295
        p95: 0.0196187
        p99: 0.0254381
      w_lateral:
        max: 0.0222607
        p50: 0.00448005
        p90: 0.0108787
        p95: 0.0125636
        p99: 0.0160553
      w_max_by_manoeuvre:
        straight: 0.0123091
        turn at cruise: 0.021296
        speed change: 0.0232506
        turn at v_min: 0.0180442
        turn at v_max: 0.0205061
        reversal every 2 steps: 0.0217913
        reversal every step: 0.0230984
        turn + speed change: 0.0180477
        random at the force bound: 0.0249442
        random inside the force bound: 0.0260099
      worst_step:
        k: 221
        manoeuvre: random inside the force bound
        w:
        - -0.0260099
        - -0.0123878
        u:
        - 0.32116
        - 0.028931
      envelope:
        max_alt_dev_m: 13.6591
        min_airspeed_mps: 41.7672
        max_airspeed_mps: 58.7683
        max_bank_deg: 11.827
        max_pitch_deg: 9.72892
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.03
      quantile: 1.0
      w_at_quantile_mps2: 0.0260099
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.127279
      force_left_mps2: 0.652721
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 3603.76
  T5_sev3_ws7.7_wind0_0_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --turbulence 3 --windspeed 7.7 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 3
      turbulence_windspeed_20ft_mps: 7.7
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0853287
        p50: 0.0172914
        p90: 0.0334589
        p95: 0.0384771
        p99: 0.0603451
      w_x:
        max: 0.0853287
        p50: 0.0109162
        p90: 0.0299389
        p95: 0.0375779
        p99: 0.0603451
      w_y:
        max: 0.0533769
        p50: 0.0114593
        p90: 0.0256475
        p95: 0.0308669
        p99: 0.0411863
      w_along:
        max: 0.0840786
        p50: 0.0138067
        p90: 0.0317485
        p95: 0.039847
        p99: 0.0633897
      w_lateral:
        max: 0.0507133
        p50: 0.0101069
        p90: 0.0219993
        p95: 0.0258189
        p99: 0.0359515
      w_max_by_manoeuvre:
        straight: 0.027447
        turn at cruise: 0.0533769
        speed change: 0.0333152
        turn at v_min: 0.043729
        turn at v_max: 0.0632723
        reversal every 2 steps: 0.0525104
        reversal every step: 0.0574178
        turn + speed change: 0.0202079
        random at the force bound: 0.0853287
        random inside the force bound: 0.0374362
      worst_step:
        k: 168
        manoeuvre: random at the force bound
        w:
        - -0.0853287
        - -0.0140459
        u:
        - -0.0397515
        - 0.112409
      envelope:
        max_alt_dev_m: 16.0099
        min_airspeed_mps: 38.013
        max_airspeed_mps: 62.8362
        max_bank_deg: 23.0818
        max_pitch_deg: 11.2555
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.09
      quantile: 1.0
      w_at_quantile_mps2: 0.0853287
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.381838
      force_left_mps2: 0.398162
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 5907.77
  T5_sev3_ws7.7_wind0_0_Fprofile_v44-56_seed1_replan:
    command: harness calibrate c172p --turbulence 3 --windspeed 7.7 --seed 1 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 3
      turbulence_windspeed_20ft_mps: 7.7
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 1
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0756172
        p50: 0.0173877
        p90: 0.0353907
        p95: 0.0411554
        p99: 0.0630596
      w_x:
        max: 0.0756172
        p50: 0.0100336
        p90: 0.0315772
        p95: 0.0393125
        p99: 0.0593647
      w_y:
        max: 0.0635694
        p50: 0.0106605
        p90: 0.0257698
        p95: 0.032375
        p99: 0.0419804
      w_along:
        max: 0.0756265
        p50: 0.0126192
        p90: 0.0336798
        p95: 0.0399275
        p99: 0.0548798
      w_lateral:
        max: 0.0632306
        p50: 0.00922232
        p90: 0.0233597
        p95: 0.0277411
        p99: 0.0436312
      w_max_by_manoeuvre:
        straight: 0.0318708
        turn at cruise: 0.0391954
        speed change: 0.031442
        turn at v_min: 0.0485064
        turn at v_max: 0.0635694
        reversal every 2 steps: 0.0324202
        reversal every step: 0.0325865
        turn + speed change: 0.0756172
        random at the force bound: 0.0640669
        random inside the force bound: 0.0509915
      worst_step:
        k: 160
        manoeuvre: turn + speed change
        w:
        - 0.0756172
        - -0.00154599
        u:
        - -0.548858
        - 0.569339
      envelope:
        max_alt_dev_m: 25.9599
        min_airspeed_mps: 37.9262
        max_airspeed_mps: 62.4574
        max_bank_deg: 18.9011
        max_pitch_deg: 11.296
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.08
      quantile: 1.0
      w_at_quantile_mps2: 0.0756172
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.339411
      force_left_mps2: 0.440589
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 5338.88
  T5_sev3_ws7.7_wind0_0_Fprofile_v44-56_seed2_replan:
    command: harness calibrate c172p --turbulence 3 --windspeed 7.7 --seed 2 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 3
      turbulence_windspeed_20ft_mps: 7.7
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 2
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.0674611
        p50: 0.0164124
        p90: 0.0329915
        p95: 0.0372467
        p99: 0.0568802
      w_x:
        max: 0.0667274
        p50: 0.0112545
        p90: 0.0273436
        p95: 0.0329688
        p99: 0.0493887
      w_y:
        max: 0.0674611
        p50: 0.0117772
        p90: 0.0273651
        p95: 0.0337094
        p99: 0.0488069
      w_along:
        max: 0.0679879
        p50: 0.0127417
        p90: 0.030519
        p95: 0.0373508
        p99: 0.0567244
      w_lateral:
        max: 0.049323
        p50: 0.00897725
        p90: 0.023553
        p95: 0.0286163
        p99: 0.0392275
      w_max_by_manoeuvre:
        straight: 0.0278721
        turn at cruise: 0.0674611
        speed change: 0.057711
        turn at v_min: 0.0354201
        turn at v_max: 0.0369609
        reversal every 2 steps: 0.0667274
        reversal every step: 0.026016
        turn + speed change: 0.0235577
        random at the force bound: 0.053569
        random inside the force bound: 0.0466925
      worst_step:
        k: 18
        manoeuvre: turn at cruise
        w:
        - 0.0300881
        - -0.0674611
        u:
        - -0.749514
        - 0.209318
      envelope:
        max_alt_dev_m: 25.262
        min_airspeed_mps: 37.9742
        max_airspeed_mps: 63.7051
        max_bank_deg: 20.8518
        max_pitch_deg: 10.8364
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.07
      quantile: 1.0
      w_at_quantile_mps2: 0.0674611
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.296985
      force_left_mps2: 0.483015
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 4869.93
  T5_sev4_ws15.4_wind0_0_Fprofile_v44-56_seed0_replan:
    command: harness calibrate c172p --turbulence 4 --windspeed 15.4 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 4
      turbulence_windspeed_20ft_mps: 15.4
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.198974
        p50: 0.0233316
        p90: 0.0497232
        p95: 0.0660737
        p99: 0.103948
      w_x:
        max: 0.110521
        p50: 0.0148376
        p90: 0.0441824
        p95: 0.0547711
        p99: 0.0803315
      w_y:
        max: 0.198974
        p50: 0.0153725
        p90: 0.0375653
        p95: 0.0461674
        p99: 0.0903863
      w_along:
        max: 0.112009
        p50: 0.0173059
        p90: 0.0463489
        p95: 0.0555304
        p99: 0.0866423
      w_lateral:
        max: 0.206485
        p50: 0.0126852
        p90: 0.0308395
        p95: 0.0386099
        p99: 0.0909839
      w_max_by_manoeuvre:
        straight: 0.0438099
        turn at cruise: 0.0920242
        speed change: 0.0451212
        turn at v_min: 0.0566157
        turn at v_max: 0.198974
        reversal every 2 steps: 0.0973747
        reversal every step: 0.0759264
        turn + speed change: 0.0326541
        random at the force bound: 0.110521
        random inside the force bound: 0.0739301
      worst_step:
        k: 90
        manoeuvre: turn at v_max
        w:
        - 0.0551889
        - -0.198974
        u:
        - -0.299473
        - 0.719617
      envelope:
        max_alt_dev_m: 26.6031
        min_airspeed_mps: 35.7907
        max_airspeed_mps: 65.9561
        max_bank_deg: 25.4226
        max_pitch_deg: 12.5389
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.2
      quantile: 1.0
      w_at_quantile_mps2: 0.198974
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.848528
      force_left_mps2: -0.0685281
      holds: false
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: inf
  T5_sev4_ws15.4_wind0_0_Fprofile_v44-56_seed1_replan:
    command: harness calibrate c172p --turbulence 4 --windspeed 15.4 --seed 1 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 4
      turbulence_windspeed_20ft_mps: 15.4
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 1
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.177797
        p50: 0.0249553
        p90: 0.0526096
        p95: 0.0670773
        p99: 0.112366
      w_x:
        max: 0.177797
        p50: 0.0165747
        p90: 0.0495944
        p95: 0.0648733
        p99: 0.112366
      w_y:
        max: 0.0956203
        p50: 0.0164968
        p90: 0.0414832
        p95: 0.0481193
        p99: 0.0582257
      w_along:
        max: 0.1778
        p50: 0.0177762
        p90: 0.0479607
        p95: 0.0644127
        p99: 0.119009
      w_lateral:
        max: 0.0769527
        p50: 0.0137244
        p90: 0.0372456
        p95: 0.044569
        p99: 0.0641795
      w_max_by_manoeuvre:
        straight: 0.0390861
        turn at cruise: 0.0679735
        speed change: 0.0967092
        turn at v_min: 0.0627269
        turn at v_max: 0.092476
        reversal every 2 steps: 0.0526096
        reversal every step: 0.0555509
        turn + speed change: 0.177797
        random at the force bound: 0.12609
        random inside the force bound: 0.138072
      worst_step:
        k: 160
        manoeuvre: turn + speed change
        w:
        - 0.177797
        - 0.00517889
        u:
        - -0.598694
        - 0.516952
      envelope:
        max_alt_dev_m: 29.5965
        min_airspeed_mps: 36.2477
        max_airspeed_mps: 64.8497
        max_bank_deg: 24.8594
        max_pitch_deg: 13.0789
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.18
      quantile: 1.0
      w_at_quantile_mps2: 0.177797
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.763675
      force_left_mps2: 0.0163247
      holds: true
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: 144092.0
  T5_sev4_ws15.4_wind0_0_Fprofile_v44-56_seed2_replan:
    command: harness calibrate c172p --turbulence 4 --windspeed 15.4 --seed 2 --v-band 44 56
    profile:
      name: c172p
      v_min_mps: 44.0
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_w_mps2: 0.05
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.0
      alt_guard_m: 20.0
      alt_kp: 0.4
      balance_ki: 0.8
      balance_kp: 2.5
      bank_rate_max_dps: 45.0
      climb_max_mps: 4.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 0.6
      pitch_kp: 2.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.3
      roll_kd: 0.6
      roll_ki: 0.2
      roll_kp: 3.0
      speed_weight: 1.0
      thr_ki: 0.03
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 32.5
      - 34.5
      - 36.5
      - 38.5
      - 40.5
      - 42.5
      - 44.0
      - 44.5
      - 46.5
      - 48.5
      - 50.0
      - 50.5
      - 52.5
      - 54.5
      - 56.0
      - 56.5
      - 58.5
      - 60.5
      - 62.5
      - 64.5
      - 66.5
      - 68.5
      full_throttle_mps2:
      - 1.07776
      - 1.1221
      - 1.16834
      - 1.20669
      - 1.22488
      - 1.22831
      - 1.21706
      - 1.21183
      - 1.18505
      - 1.14995
      - 1.11505
      - 1.10198
      - 1.04319
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
      idle_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 1.11389
      - 1.16911
      - 1.18771
      - 1.26389
      - 1.34769
      - 1.43507
      - 1.52399
      - 1.6145
      - 1.70674
      authority_mps2:
      - 0.793754
      - 0.770812
      - 0.792205
      - 0.797161
      - 0.793693
      - 0.791139
      - 0.808956
      - 0.819777
      - 0.865579
      - 0.920011
      - 0.963601
      - 0.97788
      - 1.04195
      - 0.969011
      - 0.907665
      - 0.885737
      - 0.792124
      - 0.692505
      - 0.58576
      - 0.46111
      - 0.327747
      - 0.188156
    flight:
      profile: c172p
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.78
      v_band_mps:
      - 44.0
      - 56.0
      turbulence_severity: 4
      turbulence_windspeed_20ft_mps: 15.4
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 2
      settle_s: 10.0
      n_steps: 251
      sim_time_s: 1255.0
      w_inf:
        max: 0.276164
        p50: 0.0235938
        p90: 0.0509085
        p95: 0.0688407
        p99: 0.0935524
      w_x:
        max: 0.276164
        p50: 0.0169047
        p90: 0.041758
        p95: 0.0544092
        p99: 0.0907192
      w_y:
        max: 0.0959782
        p50: 0.0161493
        p90: 0.0435806
        p95: 0.0506435
        p99: 0.0852256
      w_along:
        max: 0.27821
        p50: 0.0178502
        p90: 0.0484279
        p95: 0.0591981
        p99: 0.0804014
      w_lateral:
        max: 0.202265
        p50: 0.0132079
        p90: 0.0362638
        p95: 0.0492093
        p99: 0.0861563
      w_max_by_manoeuvre:
        straight: 0.0376838
        turn at cruise: 0.0857771
        speed change: 0.276164
        turn at v_min: 0.0512022
        turn at v_max: 0.179803
        reversal every 2 steps: 0.0975482
        reversal every step: 0.0337817
        turn + speed change: 0.0266244
        random at the force bound: 0.0766602
        random inside the force bound: 0.069832
      worst_step:
        k: 137
        manoeuvre: speed change
        w:
        - 0.276164
        - -0.0382097
        u:
        - -0.77794
        - 0.0566562
      envelope:
        max_alt_dev_m: 31.4931
        min_airspeed_mps: 34.5128
        max_airspeed_mps: 66.2971
        max_bank_deg: 23.0708
        max_pitch_deg: 11.7643
      diverged: null
    recommended:
      v_min_mps: 48.5
      v_max_mps: 56.0
      f_max_mps2: 0.78
      f_max_supported_mps2: 0.816898
      f_w_mps2: 0.28
      quantile: 1.0
      w_at_quantile_mps2: 0.276164
      headroom: 0.9
      band_found: true
      force_margin_mps2: 1.18794
      force_left_mps2: -0.407939
      holds: false
      f_w_limit_mps2: 0.183848
      tightest_turn_radius_m: inf
