"""raildyn.modal: the carbody's elastic modes (docs/carbody_modes.md). References and tolerances
are named in each physics test."""

import dataclasses
import sys

import numpy as np
import pytest
import scipy.sparse.linalg as sla

import raildyn as rd
from raildyn import modal, references
from raildyn.errors import ModelError
from raildyn.modal import beam as beam_module
from raildyn.modal import elements, fe, nastran

L = 24.0
#: a carbody-like beam; vertical and lateral differ so that no two modes are degenerate
SECTION = elements.BeamSection(mass=1600.0, roll_inertia=4000.0, pitch_inertia=0.0, yaw_inertia=0.0,
                               axial_stiffness=5e10, torsional_stiffness=2.5e10, vertical_bending_stiffness=6e9,
                               lateral_bending_stiffness=9e9)


@pytest.fixture(scope="module")
def frame_data():
    return modal.frame_carbody(modes=45)


def small_data(n=2):
    shapes = np.arange(6.0 * n).reshape(6, n) * 1e-3
    return modal.ModalData(mass=1000.0, inertia=(100.0, 200.0, 300.0), frequencies=np.arange(1, n + 1) * 10.0,
                           damping_ratios=np.full(n, 0.02), mode_names=tuple(f"m{k}" for k in range(n)),
                           nodes=(modal.InterfaceNode("a", np.array([1.0, 0.0, 0.5]), shapes),))


# --- modal data -----------------------------------------------------------------------------------
def test_modal_data_errors_name_field_value_and_expectation():
    base = small_data()
    with pytest.raises(ModelError, match=r"frequencies\[1\]' = -5.0 .*expected a frequency > 0"):
        dataclasses.replace(base, frequencies=np.array([10.0, -5.0]))
    with pytest.raises(ModelError, match=r"frequencies\[1\]' = 5.0 is below .*expected ascending"):
        dataclasses.replace(base, frequencies=np.array([10.0, 5.0]))
    with pytest.raises(ModelError, match=r"nodes\[0\]\.shapes' \(a\) has shape \(6, 3\): expected \(6, 2\)"):
        dataclasses.replace(base, nodes=(modal.InterfaceNode("a", np.zeros(3), np.zeros((6, 3))),))
    with pytest.raises(ModelError, match=r"'mass' = -1.0 is invalid: expected a mass > 0 kg"):
        dataclasses.replace(base, mass=-1.0)
    with pytest.raises(ModelError, match=r"mode_names' repeats 'x'"):
        dataclasses.replace(base, mode_names=("x", "x"))
    with pytest.raises(ModelError, match=r"damping_ratios\[0\]' = -0.1 is invalid"):
        dataclasses.replace(base, damping_ratios=np.array([-0.1, 0.0]))
    with pytest.raises(ModelError, match="principal moment -1"):
        dataclasses.replace(base, inertia=(-1.0, 2.0, 3.0))


def test_select_keeps_the_chosen_columns_and_zero_is_the_rigid_body():
    data = small_data(3)
    two = data.select(2)
    assert two.mode_names == ("m0", "m1") and np.array_equal(two.shapes("a"), data.shapes("a")[:, :2])
    picked = data.select(modes=["m2", 0])
    assert picked.mode_names == ("m0", "m2") and np.array_equal(picked.shapes("a"), data.shapes("a")[:, [0, 2]])
    rigid = data.select(0)
    assert rigid.num_modes == 0 and rigid.shapes("a").shape == (6, 0)
    with pytest.raises(ModelError, match=r"count = 4 is invalid: expected an integer 0..3"):
        data.select(4)
    b = rd.ModelBuilder(gravity=0.0)
    rigid.add_to(b, "carbody")
    model = b.finalize()
    assert model.num_coordinates == 6 and "carbody_a" in model.marker_names


# --- modal file -----------------------------------------------------------------------------------
def test_modal_file_round_trip_is_exact(tmp_path, frame_data):
    path = tmp_path / "carbody.yaml"
    modal.write_modal_file(frame_data, path)
    back = modal.read_modal_file(path)
    assert back.mode_names == frame_data.mode_names and back.node_names == frame_data.node_names
    assert np.array_equal(back.frequencies, frame_data.frequencies)
    assert np.array_equal(back.inertia, frame_data.inertia) and back.mass == frame_data.mass
    for a, b in zip(back.nodes, frame_data.nodes):
        assert np.array_equal(a.shapes, b.shapes) and np.array_equal(a.position, b.position)
    rigid = frame_data.select(0)
    assert modal.parse_modal_text(modal.modal_text(rigid)).num_modes == 0


def test_modal_file_errors_give_the_line_and_field():
    text = modal.modal_text(small_data())
    lines = text.splitlines()
    row = next(i for i, line in enumerate(lines) if line.strip().startswith("- [") and "shapes" in lines[i - 1])
    lines[row] = "      - [1.0, 2.0, 3.0, 4.0, 5.0]"
    with pytest.raises(ModelError, match=rf"line {row + 1}: field 'nodes\[0\]\.shapes\[0\]' has 5 values: expected 6"):
        modal.parse_modal_text("\n".join(lines))
    with pytest.raises(ModelError, match=r"line \d+: field 'modes\[1\]\.frequency' = 'fast' is not a number"):
        modal.parse_modal_text(text.replace("frequency: 20.0", "frequency: fast"))
    with pytest.raises(ModelError, match="anchor or alias"):
        modal.parse_modal_text(text.replace("mass: 1000.0", "mass: &m 1000.0\nsource_mass: *m"))
    with pytest.raises(ModelError, match="the tag"):
        modal.parse_modal_text(text.replace("mass: 1000.0", "mass: !!python/object:os.system 1000.0"))
    with pytest.raises(ModelError, match=r"unknown key 'colour'"):
        modal.parse_modal_text(text + "colour: red\n")
    with pytest.raises(ModelError, match=r"'format' = 'other': expected 'raildyn-modal'"):
        modal.parse_modal_text(text.replace("format: raildyn-modal", "format: other"))
    head, tail = text.split("modes:\n", 1)
    many = "modes:\n" + "".join(f"  - {{name: m{k}, frequency: {k + 1}.0, damping_ratio: 0.0}}\n"
                                for k in range(modal.MAX_MODES + 1))
    with pytest.raises(ModelError, match=rf"has {modal.MAX_MODES + 1} entries: expected at most {modal.MAX_MODES}"):
        modal.parse_modal_text(head + many + "nodes:" + tail.split("nodes:", 1)[1])
    # 1e-05 is text to YAML 1.1, a number to the modal file
    assert modal.parse_modal_text(text.replace("mass: 1000.0", "mass: 1e3")).mass == 1000.0


def test_modal_file_refuses_oversized_files(tmp_path, monkeypatch):
    from raildyn.modal import modal_file

    path = tmp_path / "big.yaml"
    path.write_text(modal.modal_text(small_data()))
    monkeypatch.setattr(modal_file, "MAX_FILE_BYTES", 100)
    with pytest.raises(ModelError, match=r"bytes: expected at most 100"):
        modal.read_modal_file(path)


# --- elements and the beam generator --------------------------------------------------------------
def test_timoshenko_element_against_the_pinned_pinned_closed_form():
    """Simply supported Timoshenko beam: det([[rho A w^2 - kGA k^2, kGA k], [kGA k, rho I w^2 - EI k^2
    - kGA]]) = 0 with k = n pi / L (Timoshenko 1921); 80 elements within 5e-4 for n = 1..3 (the
    error falls as (n h)^2: 1.3e-5, 1.3e-4, 3.9e-4 for n = 1, 2, 3 at 80 elements, a quarter at 160)."""
    ei, kga, rho_a, rho_i, length = 6e9, 4e8, 1600.0, 2000.0, 24.0
    n_el = 80
    h = length / n_el
    k_e, m_e = elements.bending_element(h, ei, kga, rho_a, rho_i)
    size = 2 * (n_el + 1)
    k, m = np.zeros((size, size)), np.zeros((size, size))
    for e in range(n_el):
        idx = np.arange(2 * e, 2 * e + 4)
        k[np.ix_(idx, idx)] += k_e
        m[np.ix_(idx, idx)] += m_e
    free = [i for i in range(size) if i not in (0, size - 2)]  # w = 0 at both ends
    values = np.sort(np.real(np.linalg.eigvals(np.linalg.solve(m[np.ix_(free, free)], k[np.ix_(free, free)]))))
    fe_freqs = np.sqrt(values[:3]) / (2 * np.pi)
    for n, f in enumerate(fe_freqs, start=1):
        kk = n * np.pi / length
        a, b = rho_a * rho_i, -(rho_a * (ei * kk**2 + kga) + rho_i * kga * kk**2)
        c = ei * kga * kk**4
        exact = np.sqrt((-b - np.sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * np.pi)
        assert f == pytest.approx(exact, rel=5e-4)
        euler = (n * np.pi / length) ** 2 * np.sqrt(ei / rho_a) / (2 * np.pi)
        assert f < 0.999 * euler  # shear and rotary inertia lower it: the test sees them


def test_beam_generator_against_closed_form_free_free_frequencies():
    """Blevins (1979) Tables 8-1, 8-19: beta_n L = 4.7300, 7.8532, 10.9956 and f_n = n/(2L)
    sqrt(GJ/(rho Ip)). With 0.25 m elements bending is within 1e-6 (Hermite cubics: 4e-9 for n = 1,
    3e-7 for n = 4; the error falls as h^4) and torsion and axial motion within 5e-4 (linear
    elements with consistent mass: (k h)^2 / 24, 4.0e-4 for n = 3; docs/carbody_modes.md)."""
    assert [round(references.free_free_beta_l(n), 4) for n in (1, 2, 3)] == [4.7300, 7.8532, 10.9956]
    data = modal.beam_carbody(modal.CarbodyBeam.uniform(L, SECTION, 0.25), modes=12)
    reference = references.free_free_beam_frequencies(L, SECTION, 4)
    for name, f in zip(data.mode_names, data.frequencies):
        family, order = name.rsplit("_", 1)
        tolerance = 1e-6 if family.endswith("bending") else 5e-4
        assert f == pytest.approx(reference[family][int(order) - 1], rel=tolerance), name
    assert {"torsion_3", "vertical_bending_4", "lateral_bending_4", "longitudinal_1"} <= set(data.mode_names)
    assert data.mass == pytest.approx(SECTION.mass * L, rel=1e-12)
    assert data.inertia[1, 1] == pytest.approx(SECTION.mass * L**3 / 12, rel=1e-12)  # rod about its centre
    assert data.inertia[0, 0] == pytest.approx(SECTION.roll_inertia * L, rel=1e-12)


def test_beam_interface_points_off_the_axis_follow_the_section():
    data = modal.beam_carbody(modal.CarbodyBeam.uniform(L, SECTION, 0.5),
                              {"axis": (3.3, 0.0, 0.0), "side": (3.3, 1.5, -2.0)}, modes=8)
    axis, side = data.shapes("axis"), data.shapes("side")
    # u_P = u + r x (0, y, z): u_x + r_y z - r_z y, u_y - r_x z, u_z + r_x y
    assert np.allclose(side[0], axis[0] + axis[4] * -2.0 - axis[5] * 1.5)
    assert np.allclose(side[1], axis[1] - axis[3] * -2.0)
    assert np.allclose(side[2], axis[2] + axis[3] * 1.5)
    t = data.mode_names.index("torsion_1")
    assert abs(side[2, t]) > 0.1 * np.abs(side[:, t]).max()  # the torsion lifts the off-axis point
    # the first bending shape between nodes from the element's interpolation (Blevins' closed form)
    vb = data.mode_names.index("vertical_bending_1")
    bl, x = references.free_free_beta_l(1), np.array([3.3, 0.0]) + L / 2
    sigma = (np.cosh(bl) - np.cos(bl)) / (np.sinh(bl) - np.sin(bl))
    shape = lambda s: np.cosh(bl * s / L) + np.cos(bl * s / L) - sigma * (np.sinh(bl * s / L) + np.sin(bl * s / L))
    exact = shape(x[0]) / np.sqrt(SECTION.mass * L)  # mass-normalised: the mean of shape^2 is 1
    assert abs(axis[2, vb]) == pytest.approx(abs(exact), rel=1e-3)


def test_free_free_modes_are_mass_normalised_and_orthogonal_to_rigid_motion():
    beam_mesh = beam_module.mesh(modal.CarbodyBeam.uniform(L, SECTION, 1.0))
    k, m = beam_module.assemble(beam_mesh)
    _, shapes = fe.free_free_modes(k, m, 10, "test")
    positions = np.column_stack([beam_mesh.x, np.zeros((beam_mesh.x.size, 2))])
    assert np.allclose(shapes.T @ (m @ shapes), np.eye(10), atol=1e-9)
    rigid = fe.rigid_fields(positions)
    assert np.abs(rigid.T @ (m @ shapes)).max() < 1e-8 * np.sqrt(SECTION.mass * L)  # mean axes
    import scipy.sparse as sp

    two_k, two_m = sp.block_diag([k, k], format="csc"), sp.block_diag([m, m], format="csc")  # two loose beams
    with pytest.raises(ModelError, match="has 12 modes near 0 Hz: expected exactly 6"):
        fe.free_free_modes(two_k, two_m, 4, "test")


# --- the frame carbody ----------------------------------------------------------------------------
def test_frame_carbody_places_the_crh3_modes(frame_data):
    """Seed 000 Fig. 4 (and seed 002 Tab. 1): diamond 9.68 Hz, first vertical bending 11.94 Hz,
    lateral bending 12.49, torsion 14.33, breathing 15.63 Hz. The default parameters are tuned to the
    first two; the tuned values hold within 1 %, the others within 6 %."""
    f = dict(zip(frame_data.mode_names, frame_data.frequencies))
    assert frame_data.mode_names[:5] == ("diamond_1", "vertical_bending_1", "lateral_bending_1", "torsion_1",
                                         "breathing_1")
    assert f["diamond_1"] == pytest.approx(9.68, rel=0.01)
    assert f["vertical_bending_1"] == pytest.approx(11.94, rel=0.01)
    assert f["lateral_bending_1"] == pytest.approx(12.49, rel=0.06)
    assert f["torsion_1"] == pytest.approx(14.33, rel=0.06)
    assert f["breathing_1"] == pytest.approx(15.63, rel=0.06)
    assert frame_data.num_modes == 45 and frame_data.mass == pytest.approx(38884.0, rel=1e-9)


def test_frame_mode_names_match_the_shapes(frame_data):
    """At mid-length: in the diamond mode roof and floor move laterally in opposite directions
    (the section shears into a parallelogram); in breathing the side walls move apart at the
    waist; in the first vertical bending the floor centre rises or falls with the roof."""
    model = modal.frame_model(modal.FrameCarbody())
    freqs, shapes = fe.free_free_modes(model.stiffness, model.mass, 6, "frame")
    names, _ = modal.frame.classify_frame_modes(model, shapes)
    mid = model.frame.bays // 2
    u = {p: shapes[fe.node_dofs(model.node(mid, p))] for p in modal.frame.POINTS}
    d, b, v = names.index("diamond_1"), names.index("breathing_1"), names.index("vertical_bending_1")
    assert u["cantrail_left"][1, d] * u["floor_left"][1, d] < 0
    assert u["waist_left"][1, b] * u["waist_right"][1, b] < 0
    assert u["floor_centre"][2, v] * u["roof_centre"][2, v] > 0
    assert abs(u["floor_centre"][2, d]) < 0.05 * np.abs(shapes[:, d]).max()  # diamond: no heave at the middle


def test_frame_mass_properties_and_errors():
    model = modal.frame_model(modal.FrameCarbody())
    props = fe.mass_properties(model.mass, model.positions)
    assert props.mass == pytest.approx(38884.0, rel=1e-9)
    assert np.allclose(props.centre_of_gravity[:2], 0.0, atol=1e-9) and -1.3 < props.centre_of_gravity[2] < 0
    with pytest.raises(ModelError, match=r"'mass' = 1000 kg is below the structure's own mass"):
        modal.frame_model(modal.FrameCarbody(mass=1000.0))
    with pytest.raises(ModelError, match=r"'bays' = 1 is invalid: expected an integer 2..400"):
        modal.FrameCarbody(bays=1)
    with pytest.raises(ModelError, match=r"'nodes\['p'\]' has x = 20 m: expected -12.0875 .. 12.0875 m"):
        modal.frame_carbody(nodes={"p": (20.0, 0.0, 0.0)}, modes=2)


# --- in the engine: the verification manual's case vehicle.modal.engine ----------------------------


# --- Nastran --------------------------------------------------------------------------------------
CG_MM = (5000.0, 0.0, 1500.0)  #: the test beam's centre of gravity in Nastran's basic axes [mm]


def beam_nastran_modes(length_unit=1e-3, mass_unit=1e3, cg_basic=CG_MM):
    """The shear-rigid test beam's 16 lowest modes, the six rigid-body ones included, as a Nastran
    run in mm and t with z up would give them: grids 100.. on the axis, their basic positions
    (model units) and the mass-normalised eigenvectors (modes x grids x 6, t1 t2 t3 r1 r2 r3)."""
    beam = modal.CarbodyBeam.uniform(L, SECTION, 1.0)
    beam_mesh = beam_module.mesh(beam)
    k, m = beam_module.assemble(beam_mesh)
    values, vectors = sla.eigsh(k, k=16, M=m, sigma=-1.0)
    order = np.argsort(values)
    values, vectors = np.clip(values[order], 0.0, None), vectors[:, order]
    vectors = fe.sign_convention(vectors / np.sqrt(np.einsum("ij,ij->j", vectors, m @ vectors)))
    r, cg = nastran.Z_UP, np.array(cg_basic)
    grids = 100 + np.arange(beam_mesh.x.size)
    positions = np.array([cg + r.T @ np.array([x, 0.0, 0.0]) / length_unit for x in beam_mesh.x])
    data = np.zeros((values.size, grids.size, 6))
    for j in range(grids.size):
        block = vectors[6 * j:6 * j + 6]
        data[:, j, :3] = (r.T @ block[:3]).T * np.sqrt(mass_unit)
        data[:, j, 3:] = (r.T @ block[3:]).T * np.sqrt(mass_unit) * length_unit
    return beam, beam_mesh, grids, positions, values, data


def require_pynastran():
    """Skips a test of the OP2 path where pyNastran is missing or cannot be imported: it is only in
    raildyn's optional 'nastran' extra (pyNastran 1.4.1 caps numpy below 2 and fails to import under
    numpy >= 2.4, np.in1d being gone); the punch path is tested everywhere."""
    pytest.importorskip("pyNastran", exc_type=ImportError)
    try:
        nastran._pynastran("pyNastran.op2.op2_geom", "pyNastran.bdf.bdf", "pyNastran.bdf.mesh_utils.mass_properties")
    except ModelError as err:
        pytest.skip(str(err))


def write_beam_op2(path):
    """The test beam's modes (beam_nastran_modes) as a Nastran OP2, through pyNastran."""
    require_pynastran()
    from cpylog import SimpleLogger
    from pyNastran.op2.op2_geom import OP2Geom
    from pyNastran.op2.tables.oug.oug_eigenvectors import RealEigenvectorArray

    beam, beam_mesh, grids, positions, values, data = beam_nastran_modes()
    op2 = OP2Geom(log=SimpleLogger(level="error"))
    for g, p in zip(grids, positions):
        op2.add_grid(int(g), p.tolist())
    node_gridtype = np.column_stack([grids, np.ones_like(grids)]).astype("int32")
    table = RealEigenvectorArray.add_modal_case(
        "OUGV1", node_gridtype, data.astype("float32"), 1, np.arange(1, values.size + 1, dtype="int32"),
        values.astype("float32"), (np.sqrt(values) / (2 * np.pi)).astype("float32"), is_sort1=True)
    table.table_code, table.tCode = 7, 7001  # an eigenvector table (pyNastran's factory makes displacements)
    table.data_code.update(table_code=7, tCode=7001)
    op2.eigenvectors[1] = table
    with nastran.quiet_pynastran():
        op2.write_op2(str(path), post=-1, nastran_format="msc")
    return beam, beam_mesh, grids


def test_nastran_op2_import_converts_units_and_axes(tmp_path):
    """The importer's modes of a beam written as a Nastran OP2 (mm, t, z up, six rigid modes)
    equal the beam generator's at the same points, to the OP2's single precision (1e-6)."""
    beam, beam_mesh, grids = write_beam_op2(tmp_path / "beam.op2")
    reference = modal.beam_carbody(beam, {"n3": (beam_mesh.x[3], 0.0, 0.0), "n12": (beam_mesh.x[12], 0.0, 0.0)},
                                   modes=10)
    data = modal.read_nastran_op2(tmp_path / "beam.op2", {"n3": int(grids[3]), "n12": int(grids[12])},
                                  mass=reference.mass, inertia=reference.inertia,
                                  centre_of_gravity=CG_MM, length_unit=1e-3, mass_unit=1e3, count=10)
    assert data.mode_names[0] == "mode7" and "6 below 1 Hz dropped" in data.source
    assert np.allclose(data.frequencies, reference.frequencies, rtol=1e-6)
    for got, want in zip(data.nodes, reference.nodes):
        assert np.allclose(got.position, want.position, atol=1e-9)
        assert np.abs(got.shapes - want.shapes).max() < 1e-6 * np.abs(want.shapes).max()
    with pytest.raises(ModelError, match=r"'interface\['x'\]' = grid 7 has no eigenvector"):
        modal.read_nastran_op2(tmp_path / "beam.op2", {"x": 7}, mass=1.0, inertia=(1, 1, 1),
                               centre_of_gravity=(0, 0, 0))
    with pytest.raises(ModelError, match="'mass', 'inertia' and 'centre_of_gravity' are missing"):
        modal.read_nastran_op2(tmp_path / "beam.op2", {"n3": int(grids[3])})


def test_nastran_bulk_data_gives_mass_and_inertia(tmp_path):
    """Two CONM2 masses of 2 t at x = -+5000 mm, y = 1000 mm (mm, t): m = 4 t, cg (0, 1000, 0),
    Iyy = Izz = 2 (2 t (5000 mm)^2) = 1e8 t mm^2 = 1e5 kg m^2, converted to raildyn axes."""
    require_pynastran()
    bdf = tmp_path / "masses.bdf"
    bdf.write_text("SOL 103\nCEND\nBEGIN BULK\n"
                   "GRID,1,,-5000.,1000.,0.\nGRID,2,,5000.,1000.,0.\n"
                   "CONM2,11,1,,2.\nCONM2,12,2,,2.\nENDDATA\n")
    mass, cg, inertia = modal.bdf_mass_properties(bdf)
    assert mass == pytest.approx(4.0) and np.allclose(cg, (0.0, 1000.0, 0.0))
    assert np.allclose(np.diag(inertia), (0.0, 1e8, 1e8))


# --- Nastran punch (native: never needs pyNastran) ------------------------------------------------
def punch_text(grids, values, data, subcase=1, first_mode=1, output="$REAL OUTPUT"):
    """A punch file as Nastran writes DISPLACEMENT(PUNCH) of SOL 103: 80-column cards (columns
    73-80 the sequence number), one header per mode, each grid a G line (t1 t2 t3) and a -CONT-
    line (r1 r2 r3) in E13.6 within 18-column fields."""
    lines = []

    def card(text):
        lines.append(f"{text:<72}{len(lines) + 1:8d}")

    for k, (value, block) in enumerate(zip(values, data), start=first_mode):
        for head in ("$TITLE   = BEAM CARBODY MODES", "$SUBTITLE=", "$LABEL   =", "$EIGENVECTOR", output,
                     f"$SUBCASE ID = {subcase:11d}", f"$EIGENVALUE = {value:14.7E}  MODE = {k:5d}"):
            card(head)
        for g, v in zip(grids, block):
            card(f"{g:10d}       G{v[0]:18.6E}{v[1]:18.6E}{v[2]:18.6E}")
            card(f"-CONT-{'':12}{v[3]:18.6E}{v[4]:18.6E}{v[5]:18.6E}")
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def beam_punch():
    """The test beam's 16 modes (six rigid) as a punch in mm, t, z up, with the beam generator's
    reference at two grids."""
    beam, beam_mesh, grids, positions, values, data = beam_nastran_modes()
    reference = modal.beam_carbody(beam, {"n3": (beam_mesh.x[3], 0.0, 0.0), "n12": (beam_mesh.x[12], 0.0, 0.0)},
                                   modes=10)
    interface = {"n3": int(grids[3]), "n12": int(grids[12])}
    options = dict(grid_positions={int(g): tuple(p) for g, p in zip(grids, positions)}, mass=reference.mass,
                   inertia=reference.inertia, centre_of_gravity=CG_MM, length_unit=1e-3, mass_unit=1e3)
    return punch_text(grids, values, data), reference, interface, options, (grids, values, data)


def test_nastran_punch_import_converts_units_and_axes(tmp_path, beam_punch, monkeypatch):
    """The punch reader's modes of the beam written as a Nastran punch (mm, t, z up, six rigid modes)
    equal the beam generator's: frequencies within 1e-7 (eigenvalues with 8 digits), shapes within
    1e-6 of their largest value (6 digits); the rigid-body modes confirm the mass normalisation.
    pyNastran is not needed (made unimportable here)."""
    monkeypatch.setitem(sys.modules, "pyNastran", None)
    text, reference, interface, options, _ = beam_punch
    path = tmp_path / "beam.pch"
    path.write_text(text)
    assert all(len(line) == 80 for line in text.splitlines())
    data = modal.read_nastran_punch(path, interface, count=10, **options)
    assert data.mode_names[0] == "mode7" and "6 below 1 Hz dropped" in data.source
    assert "mass normalisation checked on the 6 rigid-body modes" in data.source
    assert np.allclose(data.frequencies, reference.frequencies, rtol=1e-7)
    for got, want in zip(data.nodes, reference.nodes):
        assert np.allclose(got.position, want.position, atol=1e-9)
        assert np.abs(got.shapes - want.shapes).max() < 1e-6 * np.abs(want.shapes).max()
    assert data.mass == reference.mass and np.allclose(data.centre_of_gravity, (5.0, 0.0, -1.5))


def test_nastran_punch_normalisation_check(beam_punch, tmp_path):
    """MAX-normalised eigenvectors (largest component 1) fail the rigid-body check; without rigid
    modes the check cannot run and the source says so."""
    _, _, interface, options, (grids, values, data) = beam_punch
    scaled = data / np.abs(data).max(axis=(1, 2), keepdims=True)
    path = tmp_path / "max.pch"
    path.write_text(punch_text(grids, values, scaled))
    with pytest.raises(ModelError, match=r"grid 103: the six rigid-body modes there deviate .*expected "
                                         r"mass-normalised eigenvectors \(EIGRL NORM=MASS\)"):
        modal.read_nastran_punch(path, interface, **options)
    assert "not checked (normalisation_tolerance=None)" in modal.read_nastran_punch(
        path, interface, normalisation_tolerance=None, **options).source
    path.write_text(punch_text(grids, values[6:], data[6:], first_mode=7))
    elastic = modal.read_nastran_punch(path, interface, **options)
    assert elastic.num_modes == 10 and "0 rigid-body modes: the check needs 6" in elastic.source


def test_nastran_punch_skips_other_results_and_scalar_points(beam_punch):
    _, _, interface, options, (grids, values, data) = beam_punch
    other = ("$TITLE   = STATIC\n$DISPLACEMENTS\n$REAL OUTPUT\n$SUBCASE ID =           9\n"
             "       100       G      1.000000E+00      0.000000E+00      0.000000E+00\n"
             "-CONT-                  0.000000E+00      0.000000E+00      0.000000E+00\n")
    text = punch_text(grids[:2], values[:8], data[:8, :2])
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("       100       G"))
    lines[at:at] = [f"{7:10d}       S{0.5:18.6E}"]  # a scalar point, no continuation
    parsed = modal.parse_nastran_punch(other + "\n".join(lines) + "\n", "x.pch")
    assert sorted(parsed) == [1] and parsed[1].numbers == list(range(1, 9))
    assert sorted(parsed[1].vectors) == [100, 101] and parsed[1].grid_count == 2
    assert np.allclose(parsed[1].vectors[101][7], data[7, 1], rtol=1e-6)
    # Fortran drops the E of a three-digit exponent
    fortran = text.replace(f"{data[7, 1, 0]:18.6E}", "      1.234567-100", 1)
    assert modal.parse_nastran_punch(fortran)[1].vectors[101][7][0] == 1.234567e-100


def test_nastran_punch_errors_name_file_line_field_and_value(tmp_path, beam_punch, monkeypatch):
    _, _, interface, options, (grids, values, data) = beam_punch
    text = punch_text(grids[:3], values[:8], data[:8, :3])
    lines = text.splitlines()
    g = next(i for i, line in enumerate(lines) if line.startswith("       101       G"))

    def parse(changed):
        return modal.parse_nastran_punch("\n".join(changed) + "\n", "beam.pch")

    bad = lines.copy()
    bad[g] = bad[g][:36] + "      1.2345Q6E-01" + bad[g][54:]
    with pytest.raises(ModelError, match=rf"punch file beam.pch, line {g + 1}: field 't2 of grid 101' = "
                                         r"'1.2345Q6E-01' is not a number: expected a real"):
        parse(bad)
    with pytest.raises(ModelError, match=rf"line {g + 2}: .*expected the -CONT- line \(r1 r2 r3\) of grid 101 "
                                         rf"\(line {g + 1}\)"):
        parse(lines[:g + 1] + lines[g + 2:])
    with pytest.raises(ModelError, match=rf"line {g + 1}: has 81 characters: expected an 80-column card image"):
        parse(lines[:g] + [lines[g] + "9"] + lines[g + 1:])
    with pytest.raises(ModelError, match=rf"line {g + 1}: field 'sequence number' \(columns 73-80\) = '1\.0E\+00' "
                                         "is invalid"):
        parse(lines[:g] + [lines[g][:72] + " 1.0E+00"] + lines[g + 1:])
    with pytest.raises(ModelError, match=rf"line {g + 1}: field 'point type' of point 101 = 'Q' is invalid: "
                                         "expected G"):
        parse(lines[:g] + [lines[g].replace("       G", "       Q", 1)] + lines[g + 1:])
    repeated = [line.replace("MODE =     2", "MODE =     1") for line in lines]
    second = next(i for i, line in enumerate(repeated) if line.startswith("$EIGENVALUE") and i > 10)
    with pytest.raises(ModelError, match=rf"line {second + 1}: field 'MODE' = 1 repeats the mode of line 7"):
        parse(repeated)
    with pytest.raises(ModelError, match=r"line 1: .*a data line before any result header"):
        parse(lines[7:])
    with pytest.raises(ModelError, match=r"field 'output' = complex eigenvectors: expected \$REAL OUTPUT"):
        modal.parse_nastran_punch(punch_text(grids[:1], values[:1], data[:1, :1], output="$REAL-IMAGINARY OUTPUT"))
    path = tmp_path / "beam.pch"
    path.write_text(text)
    with pytest.raises(ModelError, match=rf"punch file {path}: field 'interface\['x'\]' = grid 7 has no eigenvector: "
                                         r"expected one of the 3 grids of the table \(e.g. \[100, 101, 102\]\)"):
        modal.read_nastran_punch(path, {"x": 7}, **options)
    with pytest.raises(ModelError, match=r"field 'subcase' = 3 is unknown: expected one of \[1\]"):
        modal.read_nastran_punch(path, {"a": 101}, subcase=3, **options)
    path.write_text(text + punch_text(grids[:3], values[:8], data[:8, :3], subcase=2))
    with pytest.raises(ModelError, match=r"eigenvectors of the subcases \[1, 2\]: expected the argument 'subcase'"):
        modal.read_nastran_punch(path, {"a": 101}, **options)
    assert modal.read_nastran_punch(path, {"a": 101}, subcase=2, **options).num_modes == 2
    with pytest.raises(ModelError, match="'grid_positions' and 'bdf_path' are missing"):
        modal.read_nastran_punch(path, {"a": 101}, subcase=2, mass=1.0, inertia=(1, 1, 1), centre_of_gravity=(0, 0, 0))
    from raildyn.modal import nastran_punch

    monkeypatch.setattr(nastran_punch, "MAX_PUNCH_BYTES", 100)
    with pytest.raises(ModelError, match=rf"punch file {path}: \d+ bytes: expected at most 100"):
        modal.read_nastran_punch(path, {"a": 101}, **options)
