"""A contact model composed of parts, as the bulk engine takes it: a normal law (the objects
mc.collide takes: LinearSpringDashpot, WaltonBraun, Luding, Hertz) and a tangential, a rolling
and a torsion part, each an entry of its slot's registry (contact/tangential.hpp,
contact/rolling_torsion.hpp), as LAMMPS's pair granular composes normal, tangential, rolling and
twisting sub-models.

    >>> import mesocontact as mc
    >>> c = mc.Contact(normal=mc.Luding(k1=100, kp=500, kc=20, phi_f=0.05, gamma=0.002),
    ...                tangential=mc.Coulomb(kt=200 / 7, gamma_t=0.0005, mu=0.5),
    ...                rolling=mc.LudingRolling(kr=50, mu_r=0.1))
    >>> c.normal.registry_name, c.tangential.mu, c.rolling.length
    ('luding', 0.5, 'a*')

The result is a mesocontact.bulk.ContactLaw (the C++ bulk::ContactLaw). The parts' classes are
built from their C++ tables, as the normal laws are; `part_names` lists them by slot and
registry name (the names config files use: ``[law.rolling] type = "luding"``).
"""
from ._core import part_names  # noqa: F401  (slot -> {registry name -> class})
from ._core.bulk import ContactLaw

SLOTS = ("tangential", "rolling", "torsion")
# Every part's class, slot by slot in registry order (Coulomb, Mindlin; NoRolling, LudingRolling,
# SdsRolling; NoTorsion, LudingTorsion, SdsTwisting, MarshallTwisting), each a name of this module
# and of mesocontact: a part added to a C++ registry appears here with no edit.
PART_CLASSES = tuple(cls for slot in SLOTS for cls in part_names[slot].values())
globals().update({cls.__name__: cls for cls in PART_CLASSES})
Coulomb = part_names["tangential"]["coulomb"]


def Contact(normal, tangential=None, rolling=None, torsion=None):  # noqa: N802  (reads as a type)
    """A contact model of a normal law and its parts.

    Parameters
    ----------
    normal : mesocontact law
        LinearSpringDashpot, WaltonBraun, Luding or Hertz (the object mc.collide takes).
    tangential : a tangential part (``part_names["tangential"]``: Coulomb, Mindlin), optional
        Default: no tangential force (``Coulomb(kt=0)``).
    rolling : a rolling part (``part_names["rolling"]``: NoRolling, LudingRolling, SdsRolling), optional
        Default: none.
    torsion : a torsion part (``part_names["torsion"]``: NoTorsion, LudingTorsion, SdsTwisting,
        MarshallTwisting), optional
        Default: none.

    Returns
    -------
    mesocontact.bulk.ContactLaw

    Raises
    ------
    ValueError
        A part of another slot's class (naming the classes the slot takes).
    """
    return ContactLaw(normal, tangential if tangential is not None else Coulomb(kt=0.0), rolling, torsion)
