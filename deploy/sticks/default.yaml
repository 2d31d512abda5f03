# heliflex-stick's default mapping for a game controller or joystick (SDL axis and button
# numbers; `heliflex-stick --list` shows a device's, `--calibrate` prints them live). Every
# control: axis (device index), invert (SDL's axes are -1 at full up/left/forward), dead_band
# (0..0.5 of the travel about the centre reads as centred) and expo (0..1: softer about the
# centre). Unmapped controls stay centred (the collective at mid travel).
# This mapping: a two-stick game controller in SDL's order (left x 0, left y 1, right x 2,
# right y 3): left stick pedals and collective, right stick the cyclic.
collective: {axis: 1, invert: true, dead_band: 0.0, expo: 0.0}     # left stick up = lever up
pedals: {axis: 0, invert: false, dead_band: 0.05, expo: 0.3}       # left stick right = right pedal
lateral: {axis: 2, invert: false, dead_band: 0.03, expo: 0.3}      # right stick right = right
longitudinal: {axis: 3, invert: true, dead_band: 0.03, expo: 0.3}  # right stick up = forward
buttons: {trim_release: 0, scas_toggle: 1, scas_initially_on: false}
