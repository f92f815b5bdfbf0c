# vdock scene: seed marker 600 mm in front of the rig, 40 FTU, day (1280 lx), LEDs on
# at seed 002's best currents. Keys and units: docs/simulator.md.
water:
  turbidity_ftu: 40
light:
  ambient_lux: 1280
  leds_ma: {red: 7, green: 11, blue: 2}
camera:
  exposure: auto
  noise: true
  seed: 1
frames:
  - T_left_marker: {position_mm: [60, 0, 600], ypr_deg: [0, 0, 0]}
  - T_left_marker: {position_mm: [20, 30, 700], ypr_deg: [15, -10, 5]}
