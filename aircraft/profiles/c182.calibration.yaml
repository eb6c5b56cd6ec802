# Written by `harness calibrate` (one entry per set of conditions; the command line of each is in
# its `command`). Copy the recommended values you adopt into the profile with their rationale.
calibrations:
  T5_sev0_ws0_wind0_0_Fprofile_v46-56_seed0_replan:
    command: harness calibrate c182 --v-band 46 56
    profile:
      name: c182
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_w_mps2: 0.04
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.2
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
      roll_kd: 0.8
      roll_ki: 0.2
      roll_kp: 4.0
      speed_weight: 1.0
      thr_ki: 0.1
      thr_kp: 0.6
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 35.1
      - 37.2
      - 39.3
      - 41.3
      - 43.4
      - 45.5
      - 46.0
      - 47.6
      - 49.7
      - 51.7
      - 52.0
      - 53.8
      - 55.9
      - 56.0
      - 58.0
      - 60.1
      - 62.1
      - 64.2
      - 66.3
      full_throttle_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
      idle_mps2:
      - 0.80154
      - 0.788018
      - 0.75651
      - 0.729381
      - 0.711762
      - 0.71271
      - 0.716911
      - 0.731265
      - 0.758483
      - 0.788932
      - 0.793887
      - 0.827636
      - 0.87181
      - 0.873932
      - 0.920348
      - 0.975978
      - 1.0304
      - 1.08835
      - 1.14997
      authority_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
    flight:
      profile: c182
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.3
      v_band_mps:
      - 46.0
      - 56.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 459
      sim_time_s: 2295.0
      w_inf:
        max: 0.0157581
        p50: 0.00494164
        p90: 0.00868877
        p95: 0.0109793
        p99: 0.014728
      w_x:
        max: 0.00826101
        p50: 0.00280183
        p90: 0.00666063
        p95: 0.00771437
        p99: 0.00818046
      w_y:
        max: 0.0157581
        p50: 0.00371463
        p90: 0.00868877
        p95: 0.0109793
        p99: 0.014728
      w_along:
        max: 0.00731551
        p50: 0.000153633
        p90: 0.00255867
        p95: 0.00412298
        p99: 0.00577207
      w_lateral:
        max: 0.0156651
        p50: 0.00540603
        p90: 0.00878627
        p95: 0.0110859
        p99: 0.0147703
      w_max_by_manoeuvre:
        straight: 0.0087625
        turn at cruise: 0.00586612
        speed change: 0.0143186
        turn at v_min: 0.0157581
        turn at v_max: 0.00403027
        reversal every 2 steps: 0.00939126
        reversal every step: 0.00705728
        turn + speed change: 0.00768478
        random at the force bound: 0.0156379
        random inside the force bound: 0.0146307
      worst_step:
        k: 116
        manoeuvre: turn at v_min
        w:
        - 0.00413095
        - 0.0157581
        u:
        - -0.0113672
        - 0.299665
      envelope:
        max_alt_dev_m: 3.54523
        min_airspeed_mps: 45.9977
        max_airspeed_mps: 56.0209
        max_bank_deg: 4.13091
        max_pitch_deg: 5.09945
      diverged: null
    recommended:
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_max_supported_mps2: 0.368091
      f_w_mps2: 0.02
      quantile: 1.0
      w_at_quantile_mps2: 0.0157581
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.0848528
      force_left_mps2: 0.215147
      holds: true
      f_w_limit_mps2: 0.0707107
      tightest_turn_radius_m: 9835.13
  T5_sev1_ws3_wind0_0_Fprofile_v46-56_seed0_replan:
    command: harness calibrate c182 --turbulence 1 --windspeed 3 --v-band 46 56
    profile:
      name: c182
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_w_mps2: 0.04
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.2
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
      roll_kd: 0.8
      roll_ki: 0.2
      roll_kp: 4.0
      speed_weight: 1.0
      thr_ki: 0.1
      thr_kp: 0.6
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 35.1
      - 37.2
      - 39.3
      - 41.3
      - 43.4
      - 45.5
      - 46.0
      - 47.6
      - 49.7
      - 51.7
      - 52.0
      - 53.8
      - 55.9
      - 56.0
      - 58.0
      - 60.1
      - 62.1
      - 64.2
      - 66.3
      full_throttle_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
      idle_mps2:
      - 0.80154
      - 0.788018
      - 0.75651
      - 0.729381
      - 0.711762
      - 0.71271
      - 0.716911
      - 0.731265
      - 0.758483
      - 0.788932
      - 0.793887
      - 0.827636
      - 0.87181
      - 0.873932
      - 0.920348
      - 0.975978
      - 1.0304
      - 1.08835
      - 1.14997
      authority_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
    flight:
      profile: c182
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.3
      v_band_mps:
      - 46.0
      - 56.0
      turbulence_severity: 1
      turbulence_windspeed_20ft_mps: 3.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 459
      sim_time_s: 2295.0
      w_inf:
        max: 0.0230664
        p50: 0.00553901
        p90: 0.0104663
        p95: 0.0129078
        p99: 0.016817
      w_x:
        max: 0.010931
        p50: 0.00319061
        p90: 0.00685473
        p95: 0.00796288
        p99: 0.0101455
      w_y:
        max: 0.0230664
        p50: 0.00391754
        p90: 0.0103425
        p95: 0.0129078
        p99: 0.016817
      w_along:
        max: 0.00934914
        p50: 0.00156822
        p90: 0.00386117
        p95: 0.00507663
        p99: 0.00731751
      w_lateral:
        max: 0.0231632
        p50: 0.00549745
        p90: 0.0111071
        p95: 0.0137235
        p99: 0.0168359
      w_max_by_manoeuvre:
        straight: 0.011641
        turn at cruise: 0.0120594
        speed change: 0.0144934
        turn at v_min: 0.0177399
        turn at v_max: 0.0102963
        reversal every 2 steps: 0.0103831
        reversal every step: 0.00763142
        turn + speed change: 0.0153462
        random at the force bound: 0.0230664
        random inside the force bound: 0.0177528
      worst_step:
        k: 387
        manoeuvre: random at the force bound
        w:
        - 0.00227707
        - 0.0230664
        u:
        - 0.290202
        - 0.0743394
      envelope:
        max_alt_dev_m: 3.90944
        min_airspeed_mps: 45.3329
        max_airspeed_mps: 56.9
        max_bank_deg: 4.28319
        max_pitch_deg: 5.0868
      diverged: null
    recommended:
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_max_supported_mps2: 0.368091
      f_w_mps2: 0.025
      quantile: 1.0
      w_at_quantile_mps2: 0.0230664
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.106066
      force_left_mps2: 0.193934
      holds: true
      f_w_limit_mps2: 0.0707107
      tightest_turn_radius_m: 10910.9
  T5_sev2_ws5_wind0_0_Fprofile_v46-56_seed0_replan:
    command: harness calibrate c182 --turbulence 2 --windspeed 5 --v-band 46 56
    profile:
      name: c182
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_w_mps2: 0.04
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.2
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
      roll_kd: 0.8
      roll_ki: 0.2
      roll_kp: 4.0
      speed_weight: 1.0
      thr_ki: 0.1
      thr_kp: 0.6
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 35.1
      - 37.2
      - 39.3
      - 41.3
      - 43.4
      - 45.5
      - 46.0
      - 47.6
      - 49.7
      - 51.7
      - 52.0
      - 53.8
      - 55.9
      - 56.0
      - 58.0
      - 60.1
      - 62.1
      - 64.2
      - 66.3
      full_throttle_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
      idle_mps2:
      - 0.80154
      - 0.788018
      - 0.75651
      - 0.729381
      - 0.711762
      - 0.71271
      - 0.716911
      - 0.731265
      - 0.758483
      - 0.788932
      - 0.793887
      - 0.827636
      - 0.87181
      - 0.873932
      - 0.920348
      - 0.975978
      - 1.0304
      - 1.08835
      - 1.14997
      authority_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
    flight:
      profile: c182
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.3
      v_band_mps:
      - 46.0
      - 56.0
      turbulence_severity: 2
      turbulence_windspeed_20ft_mps: 5.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 459
      sim_time_s: 2295.0
      w_inf:
        max: 0.0351395
        p50: 0.00799618
        p90: 0.0165347
        p95: 0.0199217
        p99: 0.0267113
      w_x:
        max: 0.019528
        p50: 0.00431508
        p90: 0.0105564
        p95: 0.0120496
        p99: 0.0169642
      w_y:
        max: 0.0351395
        p50: 0.00592402
        p90: 0.015957
        p95: 0.0199217
        p99: 0.0267113
      w_along:
        max: 0.0191126
        p50: 0.00391473
        p90: 0.0090701
        p95: 0.0104759
        p99: 0.014788
      w_lateral:
        max: 0.0355763
        p50: 0.00622541
        p90: 0.016879
        p95: 0.0208403
        p99: 0.0281078
      w_max_by_manoeuvre:
        straight: 0.0159394
        turn at cruise: 0.0236732
        speed change: 0.025725
        turn at v_min: 0.0297038
        turn at v_max: 0.0210091
        reversal every 2 steps: 0.012931
        reversal every step: 0.0170521
        turn + speed change: 0.0285986
        random at the force bound: 0.0351395
        random inside the force bound: 0.0322003
      worst_step:
        k: 387
        manoeuvre: random at the force bound
        w:
        - 0.00777185
        - 0.0351395
        u:
        - 0.290506
        - 0.0731423
      envelope:
        max_alt_dev_m: 5.9018
        min_airspeed_mps: 44.0652
        max_airspeed_mps: 58.392
        max_bank_deg: 4.72161
        max_pitch_deg: 6.28291
      diverged: null
    recommended:
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_max_supported_mps2: 0.368091
      f_w_mps2: 0.04
      quantile: 1.0
      w_at_quantile_mps2: 0.0351395
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.169706
      force_left_mps2: 0.130294
      holds: true
      f_w_limit_mps2: 0.0707107
      tightest_turn_radius_m: 16240.1
  T5_sev3_ws7.7_wind0_0_Fprofile_v46-56_seed0_replan:
    command: harness calibrate c182 --turbulence 3 --windspeed 7.7 --v-band 46 56
    profile:
      name: c182
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_w_mps2: 0.04
    autopilot_gains:
      acc_cmd_max_mps2: 8.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 1.2
      along_wn_radps: 0.5
      along_zeta: 1.2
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
      roll_kd: 0.8
      roll_ki: 0.2
      roll_kp: 4.0
      speed_weight: 1.0
      thr_ki: 0.1
      thr_kp: 0.6
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 35.1
      - 37.2
      - 39.3
      - 41.3
      - 43.4
      - 45.5
      - 46.0
      - 47.6
      - 49.7
      - 51.7
      - 52.0
      - 53.8
      - 55.9
      - 56.0
      - 58.0
      - 60.1
      - 62.1
      - 64.2
      - 66.3
      full_throttle_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
      idle_mps2:
      - 0.80154
      - 0.788018
      - 0.75651
      - 0.729381
      - 0.711762
      - 0.71271
      - 0.716911
      - 0.731265
      - 0.758483
      - 0.788932
      - 0.793887
      - 0.827636
      - 0.87181
      - 0.873932
      - 0.920348
      - 0.975978
      - 1.0304
      - 1.08835
      - 1.14997
      authority_mps2:
      - 0.510325
      - 0.558729
      - 0.584316
      - 0.597398
      - 0.599669
      - 0.588902
      - 0.584348
      - 0.567778
      - 0.538548
      - 0.502121
      - 0.496323
      - 0.460698
      - 0.411545
      - 0.40899
      - 0.35683
      - 0.29983
      - 0.243088
      - 0.17874
      - 0.109901
    flight:
      profile: c182
      T_s: 5.0
      mode: replan
      f_max_mps2: 0.3
      v_band_mps:
      - 46.0
      - 56.0
      turbulence_severity: 3
      turbulence_windspeed_20ft_mps: 7.7
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 459
      sim_time_s: 2295.0
      w_inf:
        max: 0.0748319
        p50: 0.0172337
        p90: 0.0363619
        p95: 0.0465147
        p99: 0.0615142
      w_x:
        max: 0.0682528
        p50: 0.00917118
        p90: 0.0231123
        p95: 0.0283216
        p99: 0.0412121
      w_y:
        max: 0.0748319
        p50: 0.0125524
        p90: 0.0341965
        p95: 0.0450425
        p99: 0.0563079
      w_along:
        max: 0.054258
        p50: 0.00890243
        p90: 0.0226733
        p95: 0.0276006
        p99: 0.0438142
      w_lateral:
        max: 0.0762215
        p50: 0.0123155
        p90: 0.0360363
        p95: 0.0457785
        p99: 0.0571118
      w_max_by_manoeuvre:
        straight: 0.0252053
        turn at cruise: 0.0500485
        speed change: 0.0505036
        turn at v_min: 0.0564115
        turn at v_max: 0.0682528
        reversal every 2 steps: 0.0314031
        reversal every step: 0.051739
        turn + speed change: 0.0643828
        random at the force bound: 0.0610447
        random inside the force bound: 0.0748319
      worst_step:
        k: 455
        manoeuvre: random inside the force bound
        w:
        - 0.0156956
        - 0.0748319
        u:
        - -0.0103323
        - -0.253794
      envelope:
        max_alt_dev_m: 22.949
        min_airspeed_mps: 40.6035
        max_airspeed_mps: 62.2975
        max_bank_deg: 13.0625
        max_pitch_deg: 10.6993
      diverged: null
    recommended:
      v_min_mps: 46.0
      v_max_mps: 56.0
      f_max_mps2: 0.3
      f_max_supported_mps2: 0.368091
      f_w_mps2: 0.075
      quantile: 1.0
      w_at_quantile_mps2: 0.0748319
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.318198
      force_left_mps2: -0.0181981
      holds: false
      f_w_limit_mps2: 0.0707107
      tightest_turn_radius_m: inf
