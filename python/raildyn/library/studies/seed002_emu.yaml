# Seed 002's study (docs/studies/002.md). The paper gives no vehicle: the high-speed EMU of seed 000
# Table A1 (library vehicle emu_seed000) stands in for it, a distributed-power EMU of the same kind
# (carbody 38 t there, 32.65 t in seed 002 Tab. 3: the study sets 32 650 kg), with its carbody
# flexible (the built-in space frame, first 30 modes, to 32 Hz: the fan's 25 Hz line needs the
# modes above it, the paper's five do not reach it; tuned to Tab. 1: diamond 9.701, vertical
# bending 11.625, torsion 12.421, lateral bending 14.163 Hz). The equipment (6400 kg, Tab. 3) replaces the
# converter; the study sets its mounts (rigid, the 10.63 Hz absorber of Tab. 3 or an isolation
# frequency of 5-9 Hz; the file alone: isolated at 8 Hz) and its fan (3200 N at 25 Hz in x, y and
# z, §2 Fig. 3). Rigid track [assumed]
# with the German high-speed spectrum of low excitation (§4: "the low excitation high-speed spectrum"),
# lead-in 50 m with a 20 m taper. SI units.
name: seed002_emu
description: >-
  seed 002: EMU with a flexible 32.65 t carbody and a 6400 kg equipment with a 25 Hz fan under it,
  on rigid track with the German low-excitation high-speed irregularity; the study varies the
  equipment's mounting and the speed.
vehicle:
  base: emu_seed000
  overrides:
    carbody:
      mass: 32650.0
      modes: frame
      num_modes: 30
      frame: {targets: {diamond_1: 9.701, vertical_bending_1: 11.625, torsion_1: 12.421, lateral_bending_1: 14.163}}
    # the equipment isolated at 8 Hz (§4's optimum; raildyn.studies.seed002.equipment(8.0), which
    # the study replaces with each mounting it compares): 6400 kg, a 4 x 2.4 x 0.8 m box [assumed],
    # four corner mounts 0.3 m above its centre of gravity [assumed] sharing k_z = (2 pi 8)^2 m
    # with k_x = 2 k_z, k_y = k_z / 2 (§4 eq. 5), damping 6 % (c = 2 zeta k / omega)
    equipment:
      - name: equipment
        mass: 6400.0
        inertia: [3413.33, 8874.67, 11605.3]
        position: [0.0, 0.0, 0.9]
        mounts:
          - {position: [2.0, 1.2, -0.3], stiffness: [8085180.0, 2021290.0, 4042590.0], damping: [19301.9, 4825.49, 9650.97]}
          - {position: [2.0, -1.2, -0.3], stiffness: [8085180.0, 2021290.0, 4042590.0], damping: [19301.9, 4825.49, 9650.97]}
          - {position: [-2.0, 1.2, -0.3], stiffness: [8085180.0, 2021290.0, 4042590.0], damping: [19301.9, 4825.49, 9650.97]}
          - {position: [-2.0, -1.2, -0.3], stiffness: [8085180.0, 2021290.0, 4042590.0], damping: [19301.9, 4825.49, 9650.97]}
track:
  kind: rigid
profiles:
  wheel: S1002
  rail: 60E1
  inclination: 0.025
solver:
  method: zhai
  step: 1.0e-4
run:
  speed: 83.3333
  distance: 1000.0
outputs:
  rate: 500.0
  channels:
    - {kind: acceleration, target: equipment_cg, component: z, name: equipment_cg.acc_z}
irregularity:
  spectrum: german_low
  seed: 1
  band: [1.0, 120.0]
  lead_in: 50.0
  taper: 20.0
loads:
  equipment_excitation:
    - {equipment: equipment, amplitude: [3200.0, 3200.0, 3200.0], frequency: 25.0}
