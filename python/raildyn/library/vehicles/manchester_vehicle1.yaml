# Manchester benchmark vehicle 1 (Iwnicki 1998), as in the reference data README. SI units.
name: Manchester benchmark vehicle 1
source: Iwnicki (1998), The Manchester Benchmarks for Rail Vehicle Simulation (reference README)
max_speed: 55.5556   # 200 km/h: assumed for the verification's checks; the benchmark defines no speed
notes:
  - "Its running stability is a property of the benchmark and is kept as the parameters give it: the
    linear critical speed on S1002 / 60E1 1:40 (1360 mm, equivalent conicity 0.177) with
    Shen-Hedrick-Elkins is in the verification manual (vehicle.hunting). The benchmark gives no
    operating speed: 200 km/h is assumed for the checks that need one."
  - "Primary vertical stiffness 1220 kN/m per axle box (one source gives 1200 kN/m)."
  - "The secondary lateral and vertical damping (32 and 20 kN s/m per side) act in parallel with the
    air spring (no series stiffness is given); the bending stiffness 10.5 kN m/rad is each air spring's
    pitch and yaw stiffness."
  - "Not in the benchmark (assumed): no axle boxes as bodies (the primary acts on the wheelset), no
    yaw dampers and no traction rod (the air springs' longitudinal stiffness holds the carbody);
    carbody length 24 m, width 3 m, floor 1.25 m above the rail."
carbody:
  mass: 32000.0
  inertia: [56800.0, 1.97e+6, 1.97e+6]
  cg_height: 1.8
  length: 24.0
  width: 3.0
  floor_height: 1.25
bogie:
  mass: 2615.0
  inertia: [1722.0, 1476.0, 3067.0]
  cg_height: 0.6
wheelset:
  mass: 1813.0
  inertia: [1120.0, 112.0, 1120.0]
  radius: 0.46
  profile: S1002
  flange_back: 1.360
geometry:
  bogie_half_distance: 9.5
  half_wheelbase: 1.28
primary:
  stiffness: [31391000.0, 3884000.0, 1220000.0]
  damping: [15000.0, 2000.0, 4000.0]
  half_spacing: 1.0
secondary:
  stiffness: [160000.0, 160000.0, 430000.0]
  damping: [0.0, 32000.0, 20000.0]
  half_spacing: 1.0
  height: 0.8275
  bending_stiffness: 10500.0
  anti_roll_stiffness: 940000.0
  bump_stop:
    clearance: 0.025
    deflection: [0.0, 0.005, 0.010, 0.015, 0.020, 0.025, 0.030, 0.035, 0.040]
    force: [0.0, 600.0, 1760.0, 3730.0, 6870.0, 11580.0, 17170.0, 29200.0, 230000.0]
