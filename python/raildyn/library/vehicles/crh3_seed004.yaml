# CRH3-type high-speed car: seed 004 (flexible carbody on flexible rail and slab track), Table 1.
# SI units. Values marked "assumed" are not in Table 1: each is a plausible value for this class of
# car, chosen as stated in the notes below.
name: CRH3-type car
source: seed 004 Table 1 (CRH3 type of train)
max_speed: 97.2222   # 350 km/h, the CRH3's maximum operating speed
notes:
  - "Table 1 prints the carbody's moments of inertia in N m^2 (1.259e+6, 1.9053e+7, 1.7979e+7). Read as
    kg m^2 they give radii of gyration of 5.7 m in roll and 22 m in pitch for a 24 m, 3 m wide body,
    which is impossible; read as weight times length squared (divided by g = 9.81) they give 1.82 m,
    7.07 m and 6.87 m, which are plausible (Velaro E's pitch inertia, 1.96e+6 kg m^2 for 47.8 t, and
    seed 000's generic 1.2e+5 / 1.65e+6 / 1.6e+6 kg m^2 agree). Decision: divided by 9.81."
  - "Wheel profile S1002G is taken as S1002 with Table 1's flange-back distance 1.353 m: S1002's taping
    line 70 mm from the back face then puts the rolling circles 1.493 m apart, Table 1's lateral span.
    On 60E1 at 1:40 (gauge 1435 mm) S1002 at 1.353 m runs on the flat of its tread 11 mm outside the
    taping line: equivalent conicity 0.015 at 1 mm, 0.018 at 3 mm (docs/contact.md)."
  - "Table 1 prints the axle box rotary arm joint's longitudinal stiffness as 1.2e+8 N/m; read as 1.2e+7
    N/m (a factor 10 slip): seed 000's EMU of the same class has 1.2e+7 N/m of primary longitudinal
    stiffness; a rotary arm's rubber node is a bush of the order of 10 MN/m radially; and with 1.2e+8 N/m
    the car has no stable speed range on its new wheels: its carbody-bogie lateral mode is undamped
    from 200 km/h (0.9 to 1.6 Hz, damping ratio -0.002 at 350 km/h, -0.036 at 450 km/h), while with
    1.2e+7 N/m it is stable to 600 km/h (docs/vehicle.md, 'Running stability of the built-in cars').
    The node's vertical stiffness is taken equal to its longitudinal one (a radial bush); its lateral
    1.25e+7 N/m is Table 1's."
  - "Assumed (not in Table 1): bogie frame mass and inertia and wheelset inertia from seed 000 Table A1
    (the same class of EMU; wheelset roll inertia taken equal to its yaw inertia 700 kg m^2, spin
    inertia 120 kg m^2); heights (frame CG 0.60 m, air spring 0.85 m, dampers 0.75 m, traction rod 0.50 m);
    half spacings (primary 1.0 m, air springs 1.0 m, secondary vertical dampers 1.1 m, yaw dampers 1.35 m);
    one secondary lateral damper per bogie (Table 1 gives one damper's values);
    axle box 150 kg with 5 kg m^2 about the axle, bearing 1e+9 N/m; the air spring's bending stiffness
    10 kN m/rad; the traction rod 5 MN/m; the lateral bump stop's progressive curve (the Manchester
    benchmark's curve beyond its gap); carbody length 24.175 m, width 2.95 m, floor 1.25 m above the rail."
carbody:
  mass: 38884.0
  inertia: [128338.4, 1942201.8, 1832721.7]   # Table 1 / 9.81 (see notes)
  cg_height: 1.656
  length: 24.175
  width: 2.95
  floor_height: 1.25
bogie:
  mass: 2900.0          # assumed (seed 000 Table A1)
  inertia: [1240.0, 2230.0, 3340.0]
  cg_height: 0.60       # assumed
wheelset:
  mass: 1820.0          # assumed (seed 000 Table A1)
  inertia: [700.0, 120.0, 700.0]
  radius: 0.46          # rolling circle diameter 0.92 m
  profile: S1002
  flange_back: 1.353
axle_box:
  mass: 150.0
  pitch_inertia: 5.0
  bearing_stiffness: 1.0e+9
geometry:
  bogie_half_distance: 8.6875   # 17.375 m between bogie centres
  half_wheelbase: 1.25          # wheelbase 2.5 m
primary:
  stiffness: [919800.0, 919800.0, 886005.0]
  half_spacing: 1.0
  vertical_damper: {damping: 10000.0, series_stiffness: 7.5e+6, half_spacing: 1.0, height: 0.46}
  rotary_arm_stiffness: [1.2e+7, 1.25e+7, 1.2e+7]   # Table 1 prints 1.2e+8 longitudinal: read as 1.2e+7 (notes)
  arm_length: 0.45
secondary:
  stiffness: [133000.0, 133000.0, 203000.0]
  half_spacing: 1.0
  height: 0.85
  bending_stiffness: 10000.0
  vertical_damper: {damping: 10000.0, series_stiffness: 5.0e+6, half_spacing: 1.1, height: 0.75}
  lateral_damper: {damping: 15000.0, series_stiffness: 4.25e+6, height: 0.75}
  yaw_damper: {damping: 225000.0, series_stiffness: 3.5e+7, half_spacing: 1.35, height: 0.75}
  anti_roll_stiffness: 4.15e+6
  traction_stiffness: 5.0e+6
  traction_height: 0.50
  bump_stop:
    clearance: 0.02
    deflection: [0.0, 0.005, 0.010, 0.015, 0.020, 0.025, 0.030, 0.035, 0.040]
    force: [0.0, 600.0, 1760.0, 3730.0, 6870.0, 11580.0, 17170.0, 29200.0, 230000.0]
