"""The .pyi stub of the compiled module lists exactly its public names (regenerate with
`pybind11-stubgen raildyn._core -o OUTDIR` and copy OUTDIR/raildyn/_core.pyi after changing the bindings)."""

import ast
from pathlib import Path

import raildyn
from raildyn import _core


def test_stub_matches_module():
    stub = Path(raildyn.__file__).with_name("_core.pyi")
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    declared |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target] if isinstance(t, ast.Name)}
    public = {name for name in dir(_core) if not name.startswith("_")}
    assert public - declared == set(), "names missing from _core.pyi"
    assert {n for n in declared if not n.startswith("_")} - public == set(), "stale names in _core.pyi"
