# High-speed EMU car with its traction converter under the floor: seed 000 (multi-point mounts of
# under-chassis equipment), Table A1 (vehicle) and Table 1 (equipment). SI units.
name: high-speed EMU car with traction converter
source: seed 000 Table A1 and Table 1
max_speed: 97.2222   # 350 km/h: seed 000 evaluates the car to 350 km/h and beyond 300 km/h
notes:
  - "Table A1 prints the primary stiffnesses as 1.2e+7, 4.9e+6 and 1e+6 'kN/m'. In kN/m a 1.8 t wheelset
    on 1e+9 N/m vertical springs would bounce at 120 Hz on its primary alone and the bogie could not
    be called suspended; in N/m they are 12 MN/m, 4.9 MN/m and 1 MN/m per axle box, the usual values
    for a high-speed bogie. Decision: N/m, per axle box."
  - "Table A1's secondary values are per bogie side, as its stiffnesses (160 / 160 / 220 kN/m, one air
    spring per side) show: the longitudinal damping (70 kN s/m) is one longitudinal (yaw) damper per
    bogie side at 1.35 m (assumed position), without series stiffness as the table gives none; the
    vertical damping (10 kN s/m) one vertical damper per air spring; the lateral damping (5 kN s/m per
    side) is one lateral damper per bogie of 2 x 5 = 10 kN s/m. (Read as 5 kN s/m per bogie, the car's
    lower sway is damped at 0.5 % of critical near 200 km/h.)"
  - "Wheels (not in the tables): S1002 with the flange-back distance of Chinese EMUs, 1.353 m (Lin et al.
    2014: Chinese wheelsets 1353 mm against Europe's 1360 mm; the seed's EMU is a Chinese high-speed
    train). On 60E1 1:40 that puts S1002 on the flat of its tread, equivalent conicity 0.018 at 3 mm;
    at 1.360 m (0.177) the car would hunt from 330 km/h, below its speed range (docs/vehicle.md)."
  - "The converter (Table 1): 8000 kg, 5 m x 2.8 m, centre of gravity 0.6 m and 0.3 m from its
    geometric centre, installed in the middle of the carbody (seed 000 section 2). Its four corner
    mounts have the seed's stiffness ratios (lateral = vertical / 3, longitudinal = vertical) and the
    dynamic vertical stiffness that gives the seed's design frequency 9.55 Hz:
    k = Me (2 pi 9.55)^2 / 4 = 7.20e+6 N/m per mount (seed 000 eq. 9 with the dynamic stiffness)."
  - "Assumed (not in the tables): heights (carbody CG 1.656 m and anti-roll bar 4.15e+6 N m/rad as the
    CRH3-type car of seed 004; frame CG 0.60 m, air spring 0.85 m, dampers 0.75 m); wheelset roll
    inertia equal to its yaw inertia (700 kg m^2) and spin inertia 120 kg m^2; the converter's
    centre 0.9 m below the carbody's centre of gravity with the mounts 0.3 m above it; the mounts'
    damping 12 kN s/m (about 5 % of critical), the rubber's damping being low (seed 000 section 2.2);
    carbody length 24.175 m, width 2.95 m, floor 1.25 m above the rail."
carbody:
  mass: 38000.0
  inertia: [1.2e+5, 1.65e+6, 1.6e+6]
  cg_height: 1.656
  length: 24.175
  width: 2.95
  floor_height: 1.25
bogie:
  mass: 2900.0
  inertia: [1240.0, 2230.0, 3340.0]
  cg_height: 0.60
wheelset:
  mass: 1820.0
  inertia: [700.0, 120.0, 700.0]
  radius: 0.46
  profile: S1002
  flange_back: 1.353   # Chinese EMUs (notes)
geometry:
  bogie_half_distance: 8.75
  half_wheelbase: 1.25
primary:
  stiffness: [1.2e+7, 4.9e+6, 1.0e+6]
  half_spacing: 1.0
  vertical_damper: {damping: 10000.0, half_spacing: 1.0, height: 0.46}
secondary:
  stiffness: [160000.0, 160000.0, 220000.0]
  half_spacing: 0.95
  height: 0.85
  vertical_damper: {damping: 10000.0, half_spacing: 0.95, height: 0.75}
  lateral_damper: {damping: 10000.0, height: 0.75}   # Table A1's 5 kN s/m per bogie side, two sides (notes)
  yaw_damper: {damping: 70000.0, half_spacing: 1.35, height: 0.75}
  anti_roll_stiffness: 4.15e+6
equipment:
  - name: traction_converter
    mass: 8000.0
    inertia: [4000.0, 6500.0, 8500.0]
    position: [0.0, 0.0, 0.9]
    eccentricity: [0.6, 0.3, 0.0]
    mounts:
      - {position: [2.5, 1.4, -0.3], stiffness: [7.20e+6, 2.40e+6, 7.20e+6], damping: [12000.0, 12000.0, 12000.0]}
      - {position: [2.5, -1.4, -0.3], stiffness: [7.20e+6, 2.40e+6, 7.20e+6], damping: [12000.0, 12000.0, 12000.0]}
      - {position: [-2.5, 1.4, -0.3], stiffness: [7.20e+6, 2.40e+6, 7.20e+6], damping: [12000.0, 12000.0, 12000.0]}
      - {position: [-2.5, -1.4, -0.3], stiffness: [7.20e+6, 2.40e+6, 7.20e+6], damping: [12000.0, 12000.0, 12000.0]}
