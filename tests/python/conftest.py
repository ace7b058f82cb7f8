import numpy as np
import pytest

import mesocontact as mc


@pytest.fixture
def pair():
    return mc.Pair(radius=1.1e-3, density=2000.0)


@pytest.fixture
def law37():
    """The fig. 3.7 law: eta = 4, beta = 1."""
    return mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)


@pytest.fixture
def rng():
    return np.random.default_rng(20261212)
