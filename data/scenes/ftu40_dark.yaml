# vdock scene: 40 FTU with no ambient light at all (0 lx, seed 002's set-up), LEDs on.
water: {turbidity_ftu: 40}
light: {ambient_lux: 0, leds_ma: {red: 7, green: 11, blue: 2}}
camera: {exposure: auto, noise: true, seed: 1}
frames:
  - T_left_marker: {position_mm: [60, 0, 600]}
