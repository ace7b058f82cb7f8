"""Coarse-graining: continuum fields of bulk runs (the micro-macro transition, thesis sec. 2.3.2).

    >>> from mesocontact import bulk, cg
    >>> ds = cg.coarse_grain("out-demo", kernel="gauss", width="1d")   # a run folder: its snapshots, time-averaged
    >>> ds.friction.plot(x="r", y="z")                                 # mu = tau / p in (r, z)
    >>> band = cg.fit_band(ds)                                         # R_c(h), W(h) with uncertainties (eq. 2.1)

The fields come from the C++ component (bulk/coarse_graining.hpp): kernel sums over the
particles and contacts of each snapshot (density, momentum, volume fraction, kinetic and
contact stress along the branch vectors (eq. 2.7), fabric (eq. 2.8), analytic kernel gradients),
averaged over snapshots and turned into the derived fields (velocity, strain rate, eigen-
decompositions, p, tau, mu, F_v, F_dev, gamma_dot, I (2.4), p* (6.11)). Every field of the
returned ``xarray.Dataset`` carries its unit in ``attrs["units"]``; masked points (too few
particles) are NaN, never zero.

Conventions: stress counts compression positive (p = tr(sigma)/3 > 0); in (r, z) vectors and
tensors are in the local cylindrical basis (r, phi, z); the strain rate's first eigenvector
(smallest eigenvalue) is the compressive direction. Time modes: "average" (sums averaged over
the snapshots of a window, so that the kinetic stress is the fluctuation about the time-averaged
mean velocity), "resolved" (one field per snapshot) and "smoothed" (a Gaussian of width
``time_width`` in time around each snapshot).

The package in layers, each module importing only those listed before it: ``fields`` (units,
options, sources, kernel sums, derived fields, the Dataset), ``band`` (the erf fits, the free
surface), ``steady`` (the steady window), ``window`` (`coarse_grain` over a window of
snapshots), ``laws`` (the band's power laws, eq. 2.2, 2.3, 5.5), ``network`` (the contact
network, ch. 4-5), ``plot`` and ``io``. Every public name is here, as ``cg.<name>``.
"""
from .band import (PLATEAU_RANGE, BandFit, band_is_resolved, band_threshold, erf_profile, fit_band, fit_profile,
                   surface_height)
from .fields import (UNITS, Options, derive, options, setup_of, snapshot_time, snapshots_in, snapshots_of,
                     sphere_volume_in_ring_cell, sphere_volume_in_slab, sums)
from .io import write_csv, write_vtk
from .laws import (PowerLawFit, WidthProfileFit, centre_profile, fit_centre_profile, fit_surface_position,
                   fit_width_profile)
from .network import (ContactNetwork, LocalBondNumber, StretchedExponentialFit, contact_network,
                      stretched_exponential_fit, stretched_exponential_mle)
from .plot import color_limits, plot_field
from .steady import SteadyWindow, drift_threshold, steady_start, steady_window
from .window import coarse_grain

__all__ = ["Options", "options", "coarse_grain", "sums", "derive", "snapshots_of", "setup_of", "BandFit", "fit_band",
           "fit_profile", "erf_profile", "band_threshold", "SteadyWindow", "steady_start", "drift_threshold", "StretchedExponentialFit",
           "stretched_exponential_mle", "band_is_resolved", "surface_height", "snapshot_time", "snapshots_in",
           "PLATEAU_RANGE", "color_limits", "steady_window", "fit_surface_position", "fit_width_profile",
           "centre_profile", "fit_centre_profile", "PowerLawFit", "WidthProfileFit", "ContactNetwork",
           "LocalBondNumber", "contact_network", "stretched_exponential_fit", "plot_field", "write_csv", "write_vtk",
           "sphere_volume_in_ring_cell", "sphere_volume_in_slab", "UNITS"]
