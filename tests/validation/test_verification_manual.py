"""The verification manual (``raildyn verify``) as tests: each case's checks must all pass.
References and tolerances are stated in each check (see raildyn/verification/)."""

import pytest

from raildyn import verification


@pytest.mark.parametrize("case", verification.cases(), ids=lambda c: c.id)
def test_case(case):
    checks = case.run()
    assert checks, f"{case.id} produced no checks"
    failed = [c for c in checks if not c.passed and not c.known_gap]
    assert not failed, "\n".join(
        f"{c.id}: {c.quantity}: value {c.value!r}, reference {c.reference!r} ± {c.allowed!r} ({c.source})"
        for c in failed
    )
    for c in checks:
        assert c.source and c.quantity and c.tolerance >= 0
    # every row says what it compares with (docs/verification.md, "Kinds of check")
    unlabelled = [c.id for c in checks if not c.kind]
    assert not unlabelled, f"checks without a kind: {unlabelled}"
    # a documented known gap must still fail: once it passes, its label (and its text) must go
    closed = [c.id for c in checks if c.known_gap and c.passed]
    assert not closed, f"known gaps that now pass (remove their known_gap label and update the docs): {closed}"


def test_manual_can_fail():
    """A check outside its tolerance is reported as failed (the manual is not a rubber stamp)."""
    bad = verification.Check("x", "engine", "q", reference=1.0, value=1.1, tolerance=0.05, source="s", relative=True)
    good = verification.Check("x", "engine", "q", reference=1.0, value=1.04, tolerance=0.05, source="s", relative=True)
    nan = verification.Check("x", "engine", "q", reference=0.0, value=float("nan"), tolerance=1.0, source="s")
    assert (bad.passed, good.passed, nan.passed) == (False, True, False)
    upper = verification.Check("x", "engine", "q", 0.8, 0.81, 0.0, "s", kind="inequality", bound="upper")
    lower = verification.Check("x", "engine", "q", 0.8, 0.81, 0.0, "s", kind="inequality", bound="lower")
    assert (upper.passed, lower.passed) == (False, True)
    gap = verification.Check("x", "engine", "q", 1.0, 2.0, 0.1, "s", kind="independent", known_gap="why")
    assert (gap.passed, gap.verdict) == (False, "known gap")
    with pytest.raises(ValueError, match="kind"):
        verification.Check("x", "engine", "q", 1.0, 1.0, 0.1, "s", kind="golden")
    with pytest.raises(ValueError, match="bound"):
        verification.Check("x", "engine", "q", 1.0, 1.0, 0.1, "s", kind="inequality")
