# Written by `harness calibrate` (one entry per set of conditions; the command line of each is in
# its `command`). Copy the recommended values you adopt into the profile with their rationale.
calibrations:
  T1_sev0_ws0_wind0_0_Fprofile_seed0_replan:
    command: harness calibrate f16 --T 1
    profile:
      name: f16
      v_min_mps: 150.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_w_mps2: 0.2
    autopilot_gains:
      acc_cmd_max_mps2: 10.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 6.0
      along_wn_radps: 0.5
      along_zeta: 1.2
      alt_guard_m: 20.0
      alt_kp: 0.6
      balance_ki: 0.6
      balance_kp: 2.0
      bank_rate_max_dps: 45.0
      climb_max_mps: 10.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 1.5
      pitch_kp: 6.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.6
      roll_kd: 0.25
      roll_ki: 0.0
      roll_kp: 1.2
      speed_weight: 0.0
      thr_ki: 0.1
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 86.0
      - 94.0
      - 102.0
      - 110.0
      - 118.0
      - 126.0
      - 134.0
      - 142.0
      - 150.0
      - 158.0
      - 166.0
      - 174.0
      - 182.0
      - 190.0
      - 198.0
      - 200.0
      - 206.0
      - 214.0
      - 222.0
      - 230.0
      - 238.0
      - 246.0
      - 250.0
      - 254.0
      - 262.0
      - 270.0
      - 278.0
      - 286.0
      - 294.0
      - 302.0
      - 310.0
      - 318.0
      full_throttle_mps2:
      - 7.01043
      - 7.0823
      - 7.1241
      - 7.14772
      - 7.17681
      - 7.18513
      - 7.16315
      - 7.10895
      - 7.0237
      - 6.93063
      - 6.83227
      - 6.73651
      - 6.64525
      - 6.55506
      - 6.45918
      - 6.43431
      - 6.3576
      - 6.25042
      - 6.13773
      - 6.01965
      - 5.88594
      - 5.69865
      - 5.5821
      - 5.45424
      - 5.19036
      - 4.91178
      - 4.61749
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
      idle_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.816
      - 5.09291
      - 5.38639
      - 5.6933
      - 6.01359
      authority_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
    flight:
      profile: f16
      T_s: 1.0
      mode: replan
      f_max_mps2: 1.4
      v_band_mps:
      - 158.0
      - 250.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 1660
      sim_time_s: 1660.0
      w_inf:
        max: 2.88713
        p50: 0.0775228
        p90: 1.18742
        p95: 1.98112
        p99: 2.47517
      w_x:
        max: 2.88713
        p50: 0.0362588
        p90: 0.55818
        p95: 1.03145
        p99: 1.91228
      w_y:
        max: 2.50557
        p50: 0.0741117
        p90: 1.10608
        p95: 1.7431
        p99: 2.47161
      w_along:
        max: 1.09994
        p50: 0.0110255
        p90: 0.351437
        p95: 0.381083
        p99: 0.798987
      w_lateral:
        max: 3.07087
        p50: 0.0811332
        p90: 1.33875
        p95: 2.45448
        p99: 2.52337
      w_max_by_manoeuvre:
        straight: 0.403751
        turn at cruise: 2.88713
        speed change: 0.571985
        turn at v_min: 0.269798
        turn at v_max: 0.539438
        reversal every 2 steps: 0.724031
        reversal every step: 1.20508
        turn + speed change: 0.784567
        random at the force bound: 1.11188
        random inside the force bound: 1.048
      worst_step:
        k: 248
        manoeuvre: turn at cruise
        w:
        - 2.88713
        - -1.09167
        u:
        - 1.35151
        - -0.365152
      envelope:
        max_alt_dev_m: 15.1155
        min_airspeed_mps: 157.764
        max_airspeed_mps: 250.274
        max_bank_deg: 20.7148
        max_pitch_deg: 5.21516
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41879
      f_w_mps2: 2.89
      quantile: 1.0
      w_at_quantile_mps2: 2.88713
      headroom: 0.9
      band_found: true
      force_margin_mps2: 12.2612
      force_left_mps2: -10.8612
      holds: false
      f_w_limit_mps2: 0.329983
      tightest_turn_radius_m: inf
  T5_sev0_ws0_wind0_0_Fprofile_seed0_replan:
    command: harness calibrate f16
    profile:
      name: f16
      v_min_mps: 150.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_w_mps2: 0.2
    autopilot_gains:
      acc_cmd_max_mps2: 10.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 6.0
      along_wn_radps: 0.5
      along_zeta: 1.2
      alt_guard_m: 20.0
      alt_kp: 0.6
      balance_ki: 0.6
      balance_kp: 2.0
      bank_rate_max_dps: 45.0
      climb_max_mps: 10.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 1.5
      pitch_kp: 6.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.6
      roll_kd: 0.25
      roll_ki: 0.0
      roll_kp: 1.2
      speed_weight: 0.0
      thr_ki: 0.1
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 86.0
      - 94.0
      - 102.0
      - 110.0
      - 118.0
      - 126.0
      - 134.0
      - 142.0
      - 150.0
      - 158.0
      - 166.0
      - 174.0
      - 182.0
      - 190.0
      - 198.0
      - 200.0
      - 206.0
      - 214.0
      - 222.0
      - 230.0
      - 238.0
      - 246.0
      - 250.0
      - 254.0
      - 262.0
      - 270.0
      - 278.0
      - 286.0
      - 294.0
      - 302.0
      - 310.0
      - 318.0
      full_throttle_mps2:
      - 7.01043
      - 7.0823
      - 7.1241
      - 7.14772
      - 7.17681
      - 7.18513
      - 7.16315
      - 7.10895
      - 7.0237
      - 6.93063
      - 6.83227
      - 6.73651
      - 6.64525
      - 6.55506
      - 6.45918
      - 6.43431
      - 6.3576
      - 6.25042
      - 6.13773
      - 6.01965
      - 5.88594
      - 5.69865
      - 5.5821
      - 5.45424
      - 5.19036
      - 4.91178
      - 4.61749
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
      idle_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.816
      - 5.09291
      - 5.38639
      - 5.6933
      - 6.01359
      authority_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
    flight:
      profile: f16
      T_s: 5.0
      mode: replan
      f_max_mps2: 1.4
      v_band_mps:
      - 158.0
      - 250.0
      turbulence_severity: 0
      turbulence_windspeed_20ft_mps: 0.0
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 427
      sim_time_s: 2135.0
      w_inf:
        max: 0.091375
        p50: 0.0259922
        p90: 0.0487602
        p95: 0.0579046
        p99: 0.0718564
      w_x:
        max: 0.091375
        p50: 0.015448
        p90: 0.0430743
        p95: 0.0538363
        p99: 0.0718564
      w_y:
        max: 0.062196
        p50: 0.0166197
        p90: 0.0351974
        p95: 0.0420173
        p99: 0.0577371
      w_along:
        max: 0.0906795
        p50: 0.00299963
        p90: 0.0328399
        p95: 0.0522902
        p99: 0.0717823
      w_lateral:
        max: 0.0632547
        p50: 0.0251977
        p90: 0.0407321
        p95: 0.0486794
        p99: 0.0584702
      w_max_by_manoeuvre:
        straight: 0.0237797
        turn at cruise: 0.0616118
        speed change: 0.0436838
        turn at v_min: 0.0394588
        turn at v_max: 0.0568013
        reversal every 2 steps: 0.0593373
        reversal every step: 0.062196
        turn + speed change: 0.0394979
        random at the force bound: 0.091375
        random inside the force bound: 0.060439
      worst_step:
        k: 394
        manoeuvre: random at the force bound
        w:
        - 0.091375
        - 0.001943
        u:
        - -1.3779
        - -0.26008
      envelope:
        max_alt_dev_m: 16.3362
        min_airspeed_mps: 157.754
        max_airspeed_mps: 249.938
        max_bank_deg: 18.572
        max_pitch_deg: 5.0088
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41879
      f_w_mps2: 0.095
      quantile: 1.0
      w_at_quantile_mps2: 0.091375
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.403051
      force_left_mps2: 0.996949
      holds: true
      f_w_limit_mps2: 0.329983
      tightest_turn_radius_m: 25040.4
  T5_sev3_ws7.7_wind0_0_Fprofile_seed0_replan:
    command: harness calibrate f16 --turbulence 3 --windspeed 7.7
    profile:
      name: f16
      v_min_mps: 150.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_w_mps2: 0.2
    autopilot_gains:
      acc_cmd_max_mps2: 10.0
      acc_tau_s: 0.1
      along_cmd_max_mps2: 6.0
      along_wn_radps: 0.5
      along_zeta: 1.2
      alt_guard_m: 20.0
      alt_kp: 0.6
      balance_ki: 0.6
      balance_kp: 2.0
      bank_rate_max_dps: 45.0
      climb_max_mps: 10.0
      lat_acc_k: 1.5
      lat_acc_ki: 0.0
      pitch_kd: 1.5
      pitch_kp: 6.0
      pitch_turn_ff: 0.06
      pos_wn_radps: 0.5
      pos_zeta: 0.9
      preview_s: 0.6
      roll_kd: 0.25
      roll_ki: 0.0
      roll_kp: 1.2
      speed_weight: 0.0
      thr_ki: 0.1
      thr_kp: 0.3
      thr_turn_ff: 0.3
      throttle_max: 1.0
      throttle_min: 0.0
      yaw_kr: 2.0
    along_track_authority:
      speed_mps:
      - 86.0
      - 94.0
      - 102.0
      - 110.0
      - 118.0
      - 126.0
      - 134.0
      - 142.0
      - 150.0
      - 158.0
      - 166.0
      - 174.0
      - 182.0
      - 190.0
      - 198.0
      - 200.0
      - 206.0
      - 214.0
      - 222.0
      - 230.0
      - 238.0
      - 246.0
      - 250.0
      - 254.0
      - 262.0
      - 270.0
      - 278.0
      - 286.0
      - 294.0
      - 302.0
      - 310.0
      - 318.0
      full_throttle_mps2:
      - 7.01043
      - 7.0823
      - 7.1241
      - 7.14772
      - 7.17681
      - 7.18513
      - 7.16315
      - 7.10895
      - 7.0237
      - 6.93063
      - 6.83227
      - 6.73651
      - 6.64525
      - 6.55506
      - 6.45918
      - 6.43431
      - 6.3576
      - 6.25042
      - 6.13773
      - 6.01965
      - 5.88594
      - 5.69865
      - 5.5821
      - 5.45424
      - 5.19036
      - 4.91178
      - 4.61749
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
      idle_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.816
      - 5.09291
      - 5.38639
      - 5.6933
      - 6.01359
      authority_mps2:
      - 1.35322
      - 1.43561
      - 1.52846
      - 1.49222
      - 1.41459
      - 1.41267
      - 1.44315
      - 1.48449
      - 1.52428
      - 1.57643
      - 1.71709
      - 1.87479
      - 2.0371
      - 2.20404
      - 2.38172
      - 2.4307
      - 2.58113
      - 2.78583
      - 2.99524
      - 3.20934
      - 3.42813
      - 3.65159
      - 3.76506
      - 3.87967
      - 4.10374
      - 4.31426
      - 4.55371
      - 4.3082
      - 3.98478
      - 3.633
      - 3.24431
      - 2.83808
    flight:
      profile: f16
      T_s: 5.0
      mode: replan
      f_max_mps2: 1.4
      v_band_mps:
      - 158.0
      - 250.0
      turbulence_severity: 3
      turbulence_windspeed_20ft_mps: 7.7
      wind_ned_mps:
      - 0.0
      - 0.0
      - 0.0
      seed: 0
      settle_s: 10.0
      n_steps: 427
      sim_time_s: 2135.0
      w_inf:
        max: 0.124984
        p50: 0.0280268
        p90: 0.0602489
        p95: 0.0764894
        p99: 0.0893999
      w_x:
        max: 0.124984
        p50: 0.0158672
        p90: 0.0507103
        p95: 0.0643392
        p99: 0.0862745
      w_y:
        max: 0.104577
        p50: 0.0174122
        p90: 0.0464991
        p95: 0.0596087
        p99: 0.082384
      w_along:
        max: 0.100682
        p50: 0.00478467
        p90: 0.0326026
        p95: 0.0483162
        p99: 0.0668287
      w_lateral:
        max: 0.124623
        p50: 0.0247335
        p90: 0.0586509
        p95: 0.0771841
        p99: 0.102048
      w_max_by_manoeuvre:
        straight: 0.0363861
        turn at cruise: 0.124984
        speed change: 0.039599
        turn at v_min: 0.0534022
        turn at v_max: 0.0867104
        reversal every 2 steps: 0.0824817
        reversal every step: 0.0819785
        turn + speed change: 0.0821059
        random at the force bound: 0.102062
        random inside the force bound: 0.0595515
      worst_step:
        k: 51
        manoeuvre: turn at cruise
        w:
        - 0.124984
        - -0.0045991
        u:
        - 1.38592
        - -0.193434
      envelope:
        max_alt_dev_m: 17.3812
        min_airspeed_mps: 154.664
        max_airspeed_mps: 253.114
        max_bank_deg: 22.289
        max_pitch_deg: 6.24753
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41879
      f_w_mps2: 0.125
      quantile: 1.0
      w_at_quantile_mps2: 0.124984
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.53033
      force_left_mps2: 0.86967
      holds: true
      f_w_limit_mps2: 0.329983
      tightest_turn_radius_m: 28705.1
