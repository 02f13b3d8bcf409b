import pytest

from raildyn import samples


@pytest.fixture
def oscillator():
    """10 kg on 10 kN/m with 20 N s/m: f = 5.03 Hz, zeta = 0.0316."""
    return samples.single_mass(10.0, 1.0e4, 20.0)
