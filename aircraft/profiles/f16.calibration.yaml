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
      lat_acc_k: 0.5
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
      speed_weight: 0.7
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
      - 7.00974
      - 7.08232
      - 7.12442
      - 7.14821
      - 7.17735
      - 7.18566
      - 7.16365
      - 7.10938
      - 7.02405
      - 6.93093
      - 6.83256
      - 6.73681
      - 6.64548
      - 6.55521
      - 6.45926
      - 6.43438
      - 6.35761
      - 6.25036
      - 6.1376
      - 6.01946
      - 5.88569
      - 5.69836
      - 5.58181
      - 5.45396
      - 5.19007
      - 4.91149
      - 4.61721
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
      idle_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.81632
      - 5.09324
      - 5.38671
      - 5.6936
      - 6.01391
      authority_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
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
        max: 1.05143
        p50: 0.111547
        p90: 0.190097
        p95: 0.313242
        p99: 0.742443
      w_x:
        max: 1.05143
        p50: 0.0745488
        p90: 0.140143
        p95: 0.194977
        p99: 0.676561
      w_y:
        max: 0.979603
        p50: 0.0954896
        p90: 0.157877
        p95: 0.203427
        p99: 0.453495
      w_along:
        max: 1.03189
        p50: 0.00443278
        p90: 0.0216241
        p95: 0.10554
        p99: 0.699734
      w_lateral:
        max: 0.933013
        p50: 0.116424
        p90: 0.21302
        p95: 0.228342
        p99: 0.457894
      w_max_by_manoeuvre:
        straight: 0.6319
        turn at cruise: 0.428793
        speed change: 0.599036
        turn at v_min: 0.338798
        turn at v_max: 0.48151
        reversal every 2 steps: 0.465133
        reversal every step: 0.753521
        turn + speed change: 0.854442
        random at the force bound: 1.05143
        random inside the force bound: 0.784428
      worst_step:
        k: 1627
        manoeuvre: random at the force bound
        w:
        - 1.05143
        - 0.229228
        u:
        - -1.36728
        - -0.302782
      envelope:
        max_alt_dev_m: 18.9063
        min_airspeed_mps: 157.899
        max_airspeed_mps: 250.14
        max_bank_deg: 11.1299
        max_pitch_deg: 6.99489
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41842
      f_w_mps2: 1.055
      quantile: 1.0
      w_at_quantile_mps2: 1.05143
      headroom: 0.9
      band_found: true
      force_margin_mps2: 4.47599
      force_left_mps2: -3.07599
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
      lat_acc_k: 0.5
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
      speed_weight: 0.7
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
      - 7.00974
      - 7.08232
      - 7.12442
      - 7.14821
      - 7.17735
      - 7.18566
      - 7.16365
      - 7.10938
      - 7.02405
      - 6.93093
      - 6.83256
      - 6.73681
      - 6.64548
      - 6.55521
      - 6.45926
      - 6.43438
      - 6.35761
      - 6.25036
      - 6.1376
      - 6.01946
      - 5.88569
      - 5.69836
      - 5.58181
      - 5.45396
      - 5.19007
      - 4.91149
      - 4.61721
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
      idle_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.81632
      - 5.09324
      - 5.38671
      - 5.6936
      - 6.01391
      authority_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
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
        max: 0.0974376
        p50: 0.0411607
        p90: 0.0582501
        p95: 0.0607828
        p99: 0.0740534
      w_x:
        max: 0.0796561
        p50: 0.0238985
        p90: 0.0489966
        p95: 0.0536958
        p99: 0.0604908
      w_y:
        max: 0.0974376
        p50: 0.0323172
        p90: 0.0564389
        p95: 0.0603507
        p99: 0.0721019
      w_along:
        max: 0.0558716
        p50: 0.000724004
        p90: 0.0191842
        p95: 0.0317222
        p99: 0.0496144
      w_lateral:
        max: 0.0976661
        p50: 0.0428721
        p90: 0.0612518
        p95: 0.0612924
        p99: 0.075423
      w_max_by_manoeuvre:
        straight: 0.0322006
        turn at cruise: 0.0650291
        speed change: 0.0323036
        turn at v_min: 0.0539679
        turn at v_max: 0.0796561
        reversal every 2 steps: 0.0710923
        reversal every step: 0.0677456
        turn + speed change: 0.070397
        random at the force bound: 0.0974376
        random inside the force bound: 0.0684945
      worst_step:
        k: 384
        manoeuvre: random at the force bound
        w:
        - 0.0442144
        - -0.0974376
        u:
        - -0.998548
        - 0.995549
      envelope:
        max_alt_dev_m: 20.858
        min_airspeed_mps: 157.858
        max_airspeed_mps: 249.949
        max_bank_deg: 14.3816
        max_pitch_deg: 7.49644
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41842
      f_w_mps2: 0.1
      quantile: 1.0
      w_at_quantile_mps2: 0.0974376
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.424264
      force_left_mps2: 0.975736
      holds: true
      f_w_limit_mps2: 0.329983
      tightest_turn_radius_m: 25584.8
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
      lat_acc_k: 0.5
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
      speed_weight: 0.7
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
      - 7.00974
      - 7.08232
      - 7.12442
      - 7.14821
      - 7.17735
      - 7.18566
      - 7.16365
      - 7.10938
      - 7.02405
      - 6.93093
      - 6.83256
      - 6.73681
      - 6.64548
      - 6.55521
      - 6.45926
      - 6.43438
      - 6.35761
      - 6.25036
      - 6.1376
      - 6.01946
      - 5.88569
      - 5.69836
      - 5.58181
      - 5.45396
      - 5.19007
      - 4.91149
      - 4.61721
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
      idle_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.81632
      - 5.09324
      - 5.38671
      - 5.6936
      - 6.01391
      authority_mps2:
      - 1.35413
      - 1.43609
      - 1.52849
      - 1.4916
      - 1.4139
      - 1.41198
      - 1.44248
      - 1.48388
      - 1.52375
      - 1.57602
      - 1.71676
      - 1.87439
      - 2.03679
      - 2.20381
      - 2.38157
      - 2.43056
      - 2.58103
      - 2.7858
      - 2.99526
      - 3.20942
      - 3.42826
      - 3.65178
      - 3.76528
      - 3.87992
      - 4.10404
      - 4.31457
      - 4.55403
      - 4.30793
      - 3.98452
      - 3.63259
      - 3.24375
      - 2.83751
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
        max: 0.143479
        p50: 0.0396546
        p90: 0.0735323
        p95: 0.0822804
        p99: 0.105427
      w_x:
        max: 0.121804
        p50: 0.020791
        p90: 0.0544317
        p95: 0.0638999
        p99: 0.0815317
      w_y:
        max: 0.143479
        p50: 0.0277883
        p90: 0.067065
        p95: 0.0805214
        p99: 0.101806
      w_along:
        max: 0.0549006
        p50: 0.00333439
        p90: 0.0196494
        p95: 0.0339096
        p99: 0.0501044
      w_lateral:
        max: 0.144133
        p50: 0.0423245
        p90: 0.0780878
        p95: 0.0867036
        p99: 0.105046
      w_max_by_manoeuvre:
        straight: 0.0356661
        turn at cruise: 0.0946729
        speed change: 0.0424839
        turn at v_min: 0.0778449
        turn at v_max: 0.121804
        reversal every 2 steps: 0.103882
        reversal every step: 0.083626
        turn + speed change: 0.0820454
        random at the force bound: 0.143479
        random inside the force bound: 0.0662218
      worst_step:
        k: 384
        manoeuvre: random at the force bound
        w:
        - 0.0403383
        - -0.143479
        u:
        - -1.00992
        - 0.983994
      envelope:
        max_alt_dev_m: 20.7358
        min_airspeed_mps: 154.68
        max_airspeed_mps: 253.296
        max_bank_deg: 19.5514
        max_pitch_deg: 7.96192
      diverged: null
    recommended:
      v_min_mps: 158.0
      v_max_mps: 250.0
      f_max_mps2: 1.4
      f_max_supported_mps2: 1.41842
      f_w_mps2: 0.145
      quantile: 1.0
      w_at_quantile_mps2: 0.143479
      headroom: 0.9
      band_found: true
      force_margin_mps2: 0.615183
      force_left_mps2: 0.784817
      holds: true
      f_w_limit_mps2: 0.329983
      tightest_turn_radius_m: 31808.7
