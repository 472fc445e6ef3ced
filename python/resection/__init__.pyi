"""Type stub of the module resection (the bindings in python/src/module.cpp).

Units: photo coordinates and their σ in mm, or pixels (column, row; the origin at the top-left
corner of the top-left pixel) with ``image=(W, H, pixel_size)``; ground coordinates in m;
angles in degrees; covariances of the exterior orientation in m and degrees (m², m·°, °²).
"""

import os
from typing import Any, List, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike

class InputError(ValueError):
    """An observation file with an error."""

    file: str
    line: int  # 1-based; 0 when the file could not be read at all
    message: str

class EOP:
    """The exterior orientation: X0 Y0 Z0 [m] in the ground frame, omega phi kappa [degrees],
    with M = R(kappa)·R(phi)·R(omega) rotating ground vectors into the image frame. A sequence
    of its 6 values (``X0, Y0, Z0, omega, phi, kappa = result.eop``)."""

    X0: float
    Y0: float
    Z0: float
    omega: float
    phi: float
    kappa: float
    def as_array(self) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, i: int) -> float: ...

class Problem:
    """A resection problem. From arrays (read in place when they are float64, whatever their
    strides; converted once otherwise; pixels are converted once into mm):

    image_xy: (n, 2) photo coordinates x y [mm], or (column, row) [px] with ``image``;
    ground_xyz: (n, 3) ground coordinates X Y Z [m];
    f: principal distance [mm] (> 0); pp: principal point (x0, y0) [mm];
    sigma: σ of the photo coordinates [mm, or px with image]: a number, (sx, sy), or (n, 2)
        per point; None: unit weights, relative precision (only σ̂0²·N⁻¹ is meaningful);
    approx: (X0, Y0, Z0 [m], omega, phi, kappa [degrees]); None: the closed-form start;
    image: (width, height, pixel_size) [px, px, mm]: image_xy are pixels (column, row);
    ids: the points' names (default "#i", i the row from 0);
    camera: a camera model of COLMAP or OpenCV instead of f and pp, exactly, as
        (MODEL, params) in pixels, e.g. ("OPENCV", [fx, fy, cx, cy, k1, k2, p1, p2]) (COLMAP's
        pixel convention, the centre of the top-left pixel at (0.5, 0.5)) or
        ("OPENCV_DISTCOEFFS", [fx, fy, cx, cy, *distCoeffs]) (cv2's camera matrix and
        distCoeffs, the centre at (0, 0)); image_xy are then pixels of that model and image
        =(width, height) (a pixel size may follow: it scales only the mm of the reports).

    Raises ValueError on wrong shapes or values. Or from resection.read(path)."""

    def __init__(
        self,
        image_xy: ArrayLike,
        ground_xyz: ArrayLike,
        *,
        f: float,
        pp: Optional[Tuple[float, float]] = None,
        sigma: Union[None, float, Tuple[float, float], ArrayLike] = None,
        approx: Optional[Sequence[float]] = None,
        image: Optional[Tuple[float, float, float]] = None,
        ids: Optional[Sequence[str]] = None,
    camera: Optional[Tuple[str, Sequence[float]]] = None,
    ) -> None: ...
    @property
    def name(self) -> str: ...  # the image's name in its file
    @property
    def num_points(self) -> int: ...
    @property
    def f(self) -> float: ...
    @property
    def approx(self) -> Optional[EOP]: ...
    @property
    def image_xy(self) -> npt.NDArray[np.float64]: ...  # (n, 2) photo coordinates [mm] (a copy)
    @property
    def ground_xyz(self) -> npt.NDArray[np.float64]: ...  # (n, 3) ground coordinates [m] (a copy)
    @property
    def ids(self) -> List[str]: ...

class Quality:
    """The quality control of an adjustment (computed on first use of Result.quality)."""

    @property
    def computed(self) -> bool: ...
    @property
    def message(self) -> str: ...  # why not, when not computed
    @property
    def global_test(self) -> dict: ...  # defined, relative, statistic, dof, lower, upper, alpha, passed
    @property
    def redundancy(self) -> npt.NDArray[np.float64]: ...  # (n, 2) r_x r_y in [0, 1]
    @property
    def w(self) -> npt.NDArray[np.float64]: ...  # (n, 2) Baarda's w
    @property
    def tau(self) -> npt.NDArray[np.float64]: ...  # (n, 2) Pope's tau
    @property
    def mdb(self) -> npt.NDArray[np.float64]: ...  # (n, 2) minimal detectable biases [mm]
    @property
    def flagged(self) -> npt.NDArray[np.bool_]: ...  # (n,) |w| or |tau| beyond the critical value
    @property
    def tau_test(self) -> bool: ...
    @property
    def critical(self) -> float: ...
    @property
    def worst_point(self) -> int: ...  # row of the largest |statistic|, -1 if none

class Result:
    """The adjustment. Fields not computed are NaN; check ``usable`` first."""

    @property
    def status(self) -> str: ...  # "converged", "diverged", "collinear_points", ...
    @property
    def usable(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def notes(self) -> List[str]: ...
    @property
    def eop(self) -> EOP: ...
    @property
    def approximation(self) -> EOP: ...
    @property
    def approximation_source(self) -> str: ...  # given, closed_form, ...
    @property
    def covariance(self) -> npt.NDArray[np.float64]: ...  # 6×6 σ̂0²·N⁻¹ [m, degrees]
    @property
    def covariance_apriori(self) -> npt.NDArray[np.float64]: ...  # 6×6 σ0²·N⁻¹ [m, degrees]
    @property
    def std(self) -> npt.NDArray[np.float64]: ...  # (6,) a posteriori [m, degrees]
    @property
    def std_apriori(self) -> npt.NDArray[np.float64]: ...  # (6,) a priori [m, degrees]
    @property
    def correlation(self) -> npt.NDArray[np.float64]: ...  # 6×6
    @property
    def sigma0_squared(self) -> float: ...  # vᵀPv / r
    @property
    def vtpv(self) -> float: ...
    @property
    def redundancy(self) -> int: ...  # r = n − u
    @property
    def relative_precision(self) -> bool: ...  # no a-priori σ: only covariance is meaningful
    @property
    def iterations(self) -> int: ...
    @property
    def residuals(self) -> npt.NDArray[np.float64]: ...  # (n, 2) v = F(Xa) − Lb [mm]
    @property
    def residuals_px(self) -> Optional[npt.NDArray[np.float64]]: ...  # (n, 2) [px: column, row]
    @property
    def rotation_matrix(self) -> npt.NDArray[np.float64]: ...  # M, ground → image frame
    @property
    def quaternion(self) -> npt.NDArray[np.float64]: ...  # (w, x, y, z) of M, w ≥ 0
    def to_opencv(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(rvec [rad], tvec [m]) of cv2: R_cv = diag(1, −1, −1)·M, tvec = −R_cv·C."""
    @property
    def quality(self) -> Quality: ...

class Screening:
    """Data snooping or robust estimation: the final adjustment of the points kept."""

    @property
    def result(self) -> Result: ...  # its residuals and quality are those of the kept points
    @property
    def message(self) -> str: ...
    @property
    def rejected(self) -> List[dict]: ...  # row, id, coordinate ("x"/"y"), statistic, by_consensus
    @property
    def kept(self) -> npt.NDArray[np.intp]: ...  # input rows of result's points
    @property
    def weights(self) -> npt.NDArray[np.float64]: ...  # per input row: IRLS weight, or 1/0 kept/removed
    @property
    def rounds(self) -> int: ...
    @property
    def refused(self) -> bool: ...  # a flagged point, but too little redundancy to remove it
    @property
    def settled(self) -> bool: ...
    @property
    def from_consensus(self) -> bool: ...

class Batch:
    """The compact results of solve_batch(), as arrays over the problems."""

    def __len__(self) -> int: ...
    @property
    def status(self) -> List[str]: ...
    @property
    def usable(self) -> npt.NDArray[np.bool_]: ...
    @property
    def eop(self) -> npt.NDArray[np.float64]: ...  # (m, 6) [m, degrees]
    @property
    def std(self) -> npt.NDArray[np.float64]: ...  # (m, 6) a posteriori [m, degrees]
    @property
    def std_apriori(self) -> npt.NDArray[np.float64]: ...  # (m, 6) a priori [m, degrees]
    @property
    def sigma0_squared(self) -> npt.NDArray[np.float64]: ...
    @property
    def iterations(self) -> npt.NDArray[np.int32]: ...
    @property
    def redundancy(self) -> npt.NDArray[np.int32]: ...

def solve(
    image_xy: Union[Problem, ArrayLike],
    ground_xyz: Optional[ArrayLike] = None,
    *,
    f: Optional[float] = None,
    pp: Optional[Tuple[float, float]] = None,
    sigma: Union[None, float, Tuple[float, float], ArrayLike] = None,
    approx: Optional[Sequence[float]] = None,
    image: Optional[Tuple[float, float, float]] = None,
    ids: Optional[Sequence[str]] = None,
    camera: Optional[Tuple[str, Sequence[float]]] = None,
    **options: Any,
) -> Result:
    """Space resection of one image: ``solve(problem)`` or ``solve(image_xy, ground_xyz,
    f=..., ...)`` with the arguments of Problem. The GIL is released while it runs. Options:
    max_iterations, position_tolerance [m], angle_tolerance [degrees], allow_upward_view,
    store_residuals; for the quality control alpha0, beta, tau_test. A failure of the solver
    is a status; a bad argument raises ValueError, an unknown option TypeError."""

def snooping(
    image_xy: Union[Problem, ArrayLike],
    ground_xyz: Optional[ArrayLike] = None,
    *,
    f: Optional[float] = None,
    pp: Optional[Tuple[float, float]] = None,
    sigma: Union[None, float, Tuple[float, float], ArrayLike] = None,
    approx: Optional[Sequence[float]] = None,
    image: Optional[Tuple[float, float, float]] = None,
    ids: Optional[Sequence[str]] = None,
    camera: Optional[Tuple[str, Sequence[float]]] = None,
    **options: Any,
) -> Screening:
    """Baarda's data snooping (docs/quality.md): the point with the largest |w| (or |tau|)
    beyond the critical value removed, one at a time, and the rest adjusted again. The
    arguments and options of solve()."""

def robust(
    image_xy: Union[Problem, ArrayLike],
    ground_xyz: Optional[ArrayLike] = None,
    *,
    f: Optional[float] = None,
    pp: Optional[Tuple[float, float]] = None,
    sigma: Union[None, float, Tuple[float, float], ArrayLike] = None,
    approx: Optional[Sequence[float]] = None,
    image: Optional[Tuple[float, float, float]] = None,
    ids: Optional[Sequence[str]] = None,
    camera: Optional[Tuple[str, Sequence[float]]] = None,
    function: str = "danish",
    **options: Any,
) -> Screening:
    """Robust estimation by iteratively reweighted least squares (function "danish" or
    "huber"), the rejected points tested again as check points. The arguments and options of
    solve()."""

@overload
def solve_batch(problems: Sequence[Problem], *, threads: int = 0, **options: Any) -> Batch:
    """Every problem solved on the library's thread pool (threads=0: all cores), the GIL
    released; from each problem's approx when it has one (else the closed-form start)."""

@overload
def solve_batch(
    image_xy: ArrayLike,
    ground_xyz: ArrayLike,
    *,
    counts: ArrayLike,
    f: float,
    pp: Optional[Tuple[float, float]] = None,
    sigma: Union[None, float, Tuple[float, float]] = None,
    approx: Optional[ArrayLike] = None,
    threads: int = 0,
    **options: Any,
) -> Batch:
    """m problems of one camera stacked in numpy arrays: image_xy (N, 2) [mm], ground_xyz
    (N, 3) [m], problem k the counts[k] rows after those of the problems before it (sum(counts)
    = N); approx (m, 6) [m, degrees], a row of NaN (or no approx) for the closed-form start.
    No Python object per problem: the fastest way to solve many."""

def read(path: Union[str, "os.PathLike[str]"]) -> List[Problem]:
    """The images of an observation file (docs/file-format.md), one Problem each; raises
    InputError naming the file, line and message of the first error."""

def read_colmap(path: Union[str, "os.PathLike[str]"], *, sigma_px: float = 1.0) -> List[Problem]:
    """Every image of a COLMAP model (a sparse/0 directory, text or binary), one Problem each:
    its camera model exactly, each 2D point that sees a 3D point a control point named by the
    3D point's id, σ = sigma_px, the stored pose its approx; raises InputError."""

def simulate(problem: Problem, *, truth: Optional[Sequence[float]] = None, runs: int = 1000,
             seed: int = 1, threads: int = 0, **options: Any) -> dict:
    """The precision the problem's geometry predicts at the true pose (truth, or the problem's
    approx) beside that of `runs` seeded noisy realisations, each adjusted: a dict of status,
    message, parameters (names), runs, usable_runs, redundancy, predicted_std, empirical_std,
    mean_error (m and degrees), predicted_correlation, empirical_correlation,
    mean_sigma0_squared (→ 1), rejection_rate (of the global test, → alpha), alpha."""
