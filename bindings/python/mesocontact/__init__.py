"""mesocontact: contact laws, binary collisions and closed forms for granular matter.

The compiled core (mesocontact._core, C++) provides the laws, pairs, single
collisions and sweeps; this package adds re-tuning and calibration
(mesocontact.tuning, mesocontact.calibration), the chapter-3 figures
(mesocontact.figures) and the command line (python3 -m mesocontact).

    >>> import mesocontact as mc
    >>> law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)   # fig. 3.7: eta = 4, beta = 1
    >>> pair = mc.Pair(radius=1.1e-3, density=2000)
    >>> r = mc.collide(law, pair, 0.3 * law.v_p(pair), method="exact")
    >>> round(r.e, 6)
    0.5

Units are SI: N/m, kg/s, m, kg, m/s.
"""
from ._core import (  # noqa: F401
    CollisionResult,
    Law,
    Pair,
    SweepResult,
    Trajectory,
    __version__,
    collide,
    law_classes,
    law_fields,
    law_names,
    sweep,
)

# The normal laws, one class per entry of the C++ registry (contact/normal_law.hpp):
# LinearSpringDashpot, WaltonBraun, Luding, Hertz, ...
LAWS = tuple(cls.__name__ for cls in law_classes)
globals().update({cls.__name__: cls for cls in law_classes})


def law_class(name):
    """The law class of a name as the class spells it ("Luding") or as config and restart files
    do (the registry name, "luding"); ValueError listing both spellings otherwise."""
    for cls in law_classes:
        if name == cls.__name__:
            return cls
    if isinstance(name, str) and name in law_names:
        return law_names[name]
    spelled = ", ".join(f"{cls.__name__} ({reg})" for reg, cls in law_names.items())
    raise ValueError(f"a law type is one of {spelled}, got {name!r}")



from . import analytics  # noqa: F401
from .contact import PART_CLASSES, Contact, part_names  # noqa: F401
globals().update({cls.__name__: cls for cls in PART_CLASSES})  # mc.Coulomb, ..., mc.MarshallTwisting
from .calibration import CalibrationResult, calibrate  # noqa: F401
from .tuning import retune_law  # noqa: F401

__all__ = [
    "CollisionResult", "Contact", "LAWS", "Law", "Pair", "SweepResult", "Trajectory",
    *(cls.__name__ for cls in PART_CLASSES), "part_names",
    "analytics", "calibrate", "CalibrationResult", "collide", "law_class", "replace", "retune_law", "sweep", *LAWS,
]


def _rebuild_law(name, parameters):
    return globals()[name](**parameters)


def _rebuild_pair(reduced_mass, reduced_radius):
    return Pair.from_reduced(reduced_mass, reduced_radius)


def _register_pickling():
    """Laws and pairs pickle by value (for multiprocessing, joblib): a law by its constructor
    parameters, a pair by its reduced mass and radius (all a collision uses)."""
    import copyreg

    for cls in law_classes:
        copyreg.pickle(cls, lambda law: (_rebuild_law, (type(law).__name__, dict(law.parameters))))
    copyreg.pickle(Pair, lambda p: (_rebuild_pair, (p.reduced_mass, p.reduced_radius)))


_register_pickling()


def replace(law, **changes):
    """A copy of `law` with some constructor arguments changed, e.g. replace(law, kc=50.0)."""
    params = dict(law.parameters)
    unknown = set(changes) - set(params)
    if unknown:
        raise ValueError(f"{type(law).__name__} has no parameter(s) {sorted(unknown)}; it has {sorted(params)}")
    params.update(changes)
    return type(law)(**params)
