# An overhung rotor: a heavy disk beyond the second magnetic bearing. Chosen, not
# measured: a solid 25 mm steel shaft of 600 mm, a 160/25 x 30 mm steel disk (4.6 kg)
# 100 mm outboard of bearing B (the proportions of lab overhung rotor kits), a small
# drive-end coupling hub, and the thesis rig's magnetic bearings (Li 2015, Table 2.2 and
# eq. 2.10: ki 97.95 N/A, ks 0.306 MN/m; the PID of eq. 3.6 in current units) with
# their sensors just outboard of each bearing (non-collocated), as on that rig.
# Every key is described in docs/rig.md. Nodes 1 (z = 0) to 9 (z = 600 mm).
# Check it with: ambkit rig samples/overhung-rig.yaml
version: 1
name: overhung disk rotor (chosen lab-scale values)
sample_rate: 5 kHz
axis_angle: 45 deg

materials:
  steel: {E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}
  lam:   {density: 7268 kg/m^3}                     # laminated AMB cores, effective

shaft:
  material: steel
  od: 25 mm
  elements:
    - {length: 40 mm}                     # 1: nodes 1-2 (coupling hub at 1)
    - {length: 60 mm}                     # 2: 2-3 (sensor A at 2, AMB A at 3)
    - {length: 87.5 mm, repeat: 4}        # 3-6: 3-7 (AMB B at 7)
    - {length: 50 mm}                     # 7: 7-8 (sensor B at 8)
    - {length: 100 mm}                    # 8: 8-9 (the overhung disk at 9)

disks:
  - {name: hub,    node: 1, od: 50 mm,  id: 25 mm, length: 30 mm, material: steel}
  - {name: core-A, node: 3, od: 70.4 mm, id: 25 mm, length: 39 mm, material: lam}
  - {name: mid,    node: 5, od: 80 mm,  id: 25 mm, length: 25 mm, material: steel}
  - {name: core-B, node: 7, od: 70.4 mm, id: 25 mm, length: 39 mm, material: lam}
  - {name: disk,   node: 9, od: 160 mm, id: 25 mm, length: 30 mm, material: steel}

ambs:
  - name: A
    node: 3
    sensor: A
    ki: 97.95 N/A
    ks: 0.306 MN/m
    pid: {kp: 15300 A/m, kint: 1020 A/(m s), kd: 13.3 A s/m, fb: 1500 rad/s}
  - name: B
    node: 7
    sensor: B
    ki: 97.95 N/A
    ks: 0.306 MN/m
    pid: {kp: 15300 A/m, kint: 1020 A/(m s), kd: 13.3 A s/m, fb: 1500 rad/s}

sensors:
  - {name: A, node: 2, x: xA, y: yA, clearance: 0.4 mm}
  - {name: B, node: 8, x: xB, y: yB, clearance: 0.4 mm}

keyphasor: {channel: key, threshold: 2.5 V, hysteresis: 0.5 V}
speed: {channel: speed}

planes:
  - {name: mid,  node: 5, holes: 8,  radius: 30 mm, hole0_angle: 0 deg}
  - {name: disk, node: 9, holes: 12, radius: 65 mm, hole0_angle: 0 deg}

damping:
  modal_ratio: 0.005
