"""Photogrammetric space resection: the exterior orientation of a photograph from ground
control points, by a rigorous least-squares adjustment of the collinearity equations, with its
precision (σ̂0², both covariances) and quality control (redundancy numbers, w-tests, MDB).

The bindings of the C++ library resection. Photo coordinates and their σ in mm (or pixels with
``image=(W, H, pixel_size)``), ground coordinates in m, angles in degrees. Numpy float64 arrays
are read in place, whatever their strides; other arrays are converted once. See
``docs/python.md`` and the type stub ``__init__.pyi``.
"""

from ._resection import (  # noqa: F401
    EOP,
    Batch,
    InputError,
    Problem,
    Quality,
    Result,
    Screening,
    __version__,
    read,
    read_colmap,
    robust,
    simulate,
    snooping,
    solve,
    solve_batch,
)

__all__ = [
    "EOP",
    "Batch",
    "InputError",
    "Problem",
    "Quality",
    "Result",
    "Screening",
    "__version__",
    "read",
    "read_colmap",
    "robust",
    "simulate",
    "snooping",
    "solve",
    "solve_batch",
]
