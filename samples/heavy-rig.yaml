# A heavy two-disk rotor on two magnetic bearings: the shaft and disks of the textbook
# two-disk rotor that the ROSS rotordynamics package ships as its example (6 elements
# of 250 mm, solid 50 mm steel; disks 280/50 x 70 mm and 350/50 x 70 mm), with an AMB
# and a collocated displacement sensor at each end instead of spring bearings.
# About 107 kg (shaft 23 kg, disks 32.6 and 51.5 kg). Its AMB-damped modes are sharp:
# amplification factors 13-20 at kd 10 A s/m (kd 40 A s/m: about 6).
# Every key is described in docs/rig.md. Nodes 1 (z = 0) to 7 (z = 1.5 m).
# Check it with: ambkit rig samples/heavy-rig.yaml
version: 1
name: heavy two-disk rotor (ROSS example on AMBs)
sample_rate: 1 kHz            # logging rate: 45 samples a revolution at 140 rad/s
axis_angle: 45 deg
# A vertical rotor (an axial bearing carries its weight): no radial gravity. Horizontal,
# its PD bearings without integral action would hold its 1050 N only with a static sag
# of 0.55-0.8 mm at the sensors (load / (kp ki - ks), kp 9000-13000 A/m), beyond the
# 0.5 mm clearance. 'ambkit simulate --gravity -90deg' shows that sag.
gravity: none

materials:
  steel: {E: 211 GPa, G: 81.2 GPa, density: 7810 kg/m^3}   # ROSS's steel

shaft:
  material: steel
  od: 50 mm
  elements:
    - {length: 250 mm, repeat: 6}         # nodes 1-7

disks:
  - {name: disk1, node: 3, od: 280 mm, id: 50 mm, length: 70 mm, material: steel}  # z = 0.5 m
  - {name: disk2, node: 5, od: 350 mm, id: 50 mm, length: 70 mm, material: steel}  # z = 1.0 m

# ki and ks as a lab would first guess them (the data sheet); the controller: PD, no
# integral (a vertical rotor: no weight to hold), kp 9000-13000 A/m is the stable range
# used for identification run-ups.
ambs:
  - name: A
    node: 1
    ki: 100 N/A
    ks: 0.2 MN/m
    pid: {kp: 11000 A/m, kint: 0 A/(m s), kd: 10 A s/m, fb: 1500 rad/s}
  - name: B
    node: 7
    ki: 100 N/A
    ks: 0.2 MN/m
    pid: {kp: 11000 A/m, kint: 0 A/(m s), kd: 10 A s/m, fb: 1500 rad/s}

# collocated sensors (at the bearing nodes), logged in mm
sensors:
  - {name: A, node: 1, x: xA, y: yA, clearance: 0.5 mm}
  - {name: B, node: 7, x: xB, y: yB, clearance: 0.5 mm}

keyphasor: {channel: key, threshold: 2.5 V, hysteresis: 0.5 V}
speed: {channel: speed}

planes:
  - {name: disk1, node: 3, holes: 12, radius: 120 mm, hole0_angle: 0 deg}
  - {name: disk2, node: 5, holes: 12, radius: 150 mm, hole0_angle: 0 deg}

damping:
  modal_ratio: 0.005
