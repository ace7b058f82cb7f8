"""A contact model composed of parts, as the bulk engine takes it: a normal law (the objects
mc.collide takes: LinearSpringDashpot, WaltonBraun, Luding, Hertz) and a tangential part.

    >>> import mesocontact as mc
    >>> c = mc.Contact(normal=mc.Luding(k1=100, kp=500, kc=20, phi_f=0.05, gamma=0.002),
    ...                tangential=mc.Coulomb(kt=200 / 7, gamma_t=0.0005, mu=0.5))
    >>> c.normal.registry_name, c.mu
    ('luding', 0.5)

The result is a mesocontact.bulk.ContactLaw (the C++ bulk::ContactLaw: contact::NormalLaw plus
the Coulomb spring of contact/tangential.hpp). Coulomb and Mindlin are the tangential parts'
classes, built from their C++ tables (contact/tangential.hpp) as the normal laws are. Rolling
and torsion resistance (appendix 3.D) are not parts yet.
"""
from ._core import Coulomb, Mindlin  # noqa: F401  (the tangential parts, from their C++ tables)


def Contact(normal, tangential=None):  # noqa: N802  (reads as a type: mc.Contact(normal=..., tangential=...))
    """A contact model of a normal law and a tangential part.

    Parameters
    ----------
    normal : mesocontact law
        LinearSpringDashpot, WaltonBraun, Luding or Hertz (the object mc.collide takes).
    tangential : Coulomb or Mindlin, optional
        Default: no tangential force.

    Returns
    -------
    mesocontact.bulk.ContactLaw
    """
    from .bulk import ContactLaw

    t = tangential if tangential is not None else Coulomb(kt=0.0)
    if isinstance(t, Mindlin):
        return ContactLaw(normal, kt=0.0, gamma_t=float(t.gamma_t), mu=float(t.mu), G_star_t=float(t.G_star))
    if not isinstance(t, Coulomb):
        raise ValueError(f"tangential must be a mesocontact.Coulomb or Mindlin, got {t!r}")
    return ContactLaw(normal, kt=float(t.kt), gamma_t=float(t.gamma_t), mu=float(t.mu))
