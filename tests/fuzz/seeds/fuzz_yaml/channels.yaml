# The Bath AMB / touchdown-bearing rig of Li (2015), as reconstructed
# from the thesis (Chapter 2, Figure 3.1, Tables 2.1-2.2, 3.1-3.2).
# Every key is described in docs/rig.md. z runs from the drive (motor) end; nodes are
# numbered from 1 at z = 0 to 15 at z = 800 mm. Check it with: ambkit rig bath-rig.yaml
version: 1
name: Bath AMB/TDB rig (Li 2015)
sample_rate: 5 kHz            # dSPACE controller and logging rate
axis_angle: 45 deg            # AMB r axis from +x; s is 90 deg further (DESIGN.md)

materials:
  steel:   {E: 200 GPa, nu: 0.3, density: 7850 kg/m^3}   # stainless shaft
  brass:   {density: 8500 kg/m^3}                          # touchdown-bearing sleeves
  lam:     {density: 7268 kg/m^3}                          # laminated AMB cores, effective

shaft:                        # 14 Timoshenko elements, 800 mm, solid 30 mm
  material: steel
  od: 30 mm
  id: 0 mm
  # kappa is left out: the solid circle's 6(1+nu)/(7+6 nu) = 0.886
  elements:
    - {length: 38 mm}                     # 1: nodes 1-2
    - {length: 86 mm}                     # 2: 2-3
    - {length: 46.5 mm, repeat: 2}        # 3-4: 3-5
    - {length: 76 mm}                     # 5: 5-6
    - {length: 53.5 mm, repeat: 4}        # 6-9: 6-10
    - {length: 76 mm}                     # 10: 10-11
    - {length: 46.5 mm, repeat: 2}        # 11-12: 11-13
    - {length: 86 mm}                     # 13: 13-14
    - {length: 38 mm}                     # 14: 14-15

# Rigid attachments: no stiffness, inertia of a uniform annulus,
# Id = m (3 (ro^2 + ri^2) + L^2) / 12, Ip = m (ro^2 + ri^2) / 2.
# The balancing disks weigh 1.08 kg each (thesis section 2.2.1: tapered bore and SKF
# H2307 adaptor sleeve), more than 80/30 x 30 mm of 7850 kg/m^3 steel (1.017 kg), so
# their mass is given and only their inertias come from the shape.
disks:
  - {name: disk1,  node: 2,  od: 80 mm,   id: 30 mm, length: 30 mm, mass: 1.08 kg}
  - {name: TDB-A,  node: 3,  od: 49.2 mm, id: 30 mm, length: 30 mm, material: brass}
  - {name: core-A, node: 5,  od: 70.4 mm, id: 30 mm, length: 39 mm, material: lam}
  - {name: disk2,  node: 8,  od: 80 mm,   id: 30 mm, length: 30 mm, mass: 1.08 kg}
  - {name: core-B, node: 11, od: 70.4 mm, id: 30 mm, length: 39 mm, material: lam}
  - {name: TDB-B,  node: 13, od: 49.2 mm, id: 30 mm, length: 30 mm, material: brass}
  - {name: disk3,  node: 14, od: 80 mm,   id: 30 mm, length: 30 mm, mass: 1.08 kg}

# Two AMBs (thesis Table 2.2, eqs. 2.10-2.11): ki = 4 k i0/s0^2, ks = 4 k i0^2/s0^3.
# The controller of eq. 3.6 in current units; sensors sit outboard (non-collocated).
ambs:
  - name: A
    node: 5
    sensor: A                 # the station whose x, y this bearing's controller reads
    ki: 97.95 N/A             # design current gain (both axes unless r/s override it)
    ks: 0.306 MN/m            # design negative stiffness
    i0: 2.5 A                 # bias current
    s0: 0.8 mm                # nominal air gap
    pole_angle: 22.5 deg      # pole half-angle
    turns: 200
    pole_area: 5.4e-4 m^2
    k: 6.269e-6 N m^2/A^2     # force constant of eq. 2.8
    i_max: 5 A                # coil current limit
    pid: {kp: 15300 A/m, kint: 1020 A/(m s), kd: 13.3 A s/m, fb: 1500 rad/s}
  - name: B
    node: 11
    sensor: B
    ki: 97.95 N/A
    ks: 0.306 MN/m
    i0: 2.5 A
    s0: 0.8 mm
    pole_angle: 22.5 deg
    turns: 200
    pole_area: 5.4e-4 m^2
    k: 6.269e-6 N m^2/A^2
    i_max: 5 A
    pid: {kp: 15300 A/m, kint: 1020 A/(m s), kd: 13.3 A s/m, fb: 1500 rad/s}
    # Chapter 5's last runs used kp = 12400 A/m on r and 13500 A/m on s, e.g.
    # r: {kp: 12400 A/m}
    # s: {kp: 13500 A/m}

# Displacement sensor stations, between each touchdown bearing and its AMB. The log
# channels are already in mm (DESIGN.md's CSV example), so no calibration. Probes
# logged in volts would take a polynomial volts -> length per channel, e.g.
# x_cal: [0 mm, 0.12706 mm/V]   (7.87 mV/um nominal, thesis section 2.8)
sensors:
  - {name: A, node: 4,  x: xA, y: yA, x_cal: none, y_cal: none, clearance: 0.4 mm}
  - {name: B, node: 12, x: xB, y: yB, x_cal: none, y_cal: none, clearance: 0.4 mm}
# clearance: the touchdown bearings' radial clearance, the rotor's travel limit there

keyphasor: {channel: key, threshold: 2.5 V, hysteresis: 0.5 V}
speed: {channel: speed}

# Balancing planes: eight equally spaced 3 mm holes on a 70 mm pitch diameter. The
# disks are mounted at different angles; the hole-0 angles here are illustrative.
planes:
  - {name: disk1, node: 2,  holes: 8, radius: 35 mm, hole0_angle: 0 deg}
  - {name: disk2, node: 8,  holes: 8, radius: 35 mm, hole0_angle: 15 deg}
  - {name: disk3, node: 14, holes: 8, radius: 35 mm, hole0_angle: 30 deg}

# A real shaft has some damping; without it the outboard sensors leave free-free
# flexural modes 6 and 7 closed-loop unstable (thesis Table 3.2, bath-rig.md).
damping:
  modal_ratio: 0.005          # of the flexural modes (0.5 %)
  eta_v: 0 s                  # viscous internal damping of eq. 3.3, off
  eta_h: 0                    # hysteretic loss factor of eq. 3.3, off

channels:
  A.x: "Model Root/Sensors/xA"
  A.y: {name: "*Sensors/yA", unit: mm}
  B.x: {name: "P2 ?"}
  B.y: probe_2_Y
  key: {name: trigger, unit: V}
  speed: {name: n_rot, unit: rpm}
