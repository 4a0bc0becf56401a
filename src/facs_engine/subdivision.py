"""Local subdivision of the lattice by corner cutting (paper §1.2, eq. 1: Chaikin's 3/4-1/4 scheme).

A *step* refines a range of columns, a range of rows, or both (columns first, then rows), ``levels``
times. It acts on the designed half before mirroring, across the whole lattice in that direction (a
row step refines the row direction of every column, a column step the column direction of every row),
so the result is again a regular n' x m' logical grid and the midline stays shared.

One level on a range ``P(first) .. P(last)`` (a polygon along the refined direction):

* **End rule.** ``P(first)`` and ``P(last)`` are kept as they are; the interior points of the range
  are replaced by the Chaikin points of the polygon ``P(first..last)``, two per coarse segment::

      Q(2k)   = 3/4 P(k) + 1/4 P(k+1)
      Q(2k+1) = 1/4 P(k) + 3/4 P(k+1)          k = first .. last-1

  so ``s = last - first`` segments become ``2s + 1`` segments and nothing outside the range moves.
* **What is preserved.** Let C(t) be the uniform quadratic B-spline of the coarse polygon, with t the
  coarse index (the piece centred on P(k) spans t in [k - 1/2, k + 1/2]). After any number of levels:

  - on ``[first + 1/2, last - 1/2]`` (between the first and the last segment's midpoints) the refined
    polygon's B-spline is exactly C (the paper's proof, eq. 2);
  - on ``t <= first - 1/2`` and ``t >= last + 1/2`` it is exactly C too, and every lattice point
    outside the range is bitwise unchanged;
  - on the two end pieces ``(first - 1/2, first + 1/2)`` and ``(last - 1/2, last + 1/2)`` it differs:
    the curve is pulled toward the kept end point (the end piece becomes a tighter quadratic plus a
    short straight run along the first segment). It still passes through the midpoints
    (P(first-1) + P(first))/2 and (P(first) + P(first+1))/2 with C's tangents there, so the curve
    stays C1, and it lies within Hausdorff distance |D| / 8 of C's end piece, where
    D = P(first-1) - 2 P(first) + P(first+1) is the corner's second difference (as levels grow the
    end piece tends to the corner's control polygon: the curve comes to interpolate P(first)).
    A straight run (D = 0) is reproduced exactly, as a point set. A range starting at row 0 (or ending on the last row) has no end piece on that
    side: the open polygon's B-spline starts at t = 1/2, so it is preserved right up to its start.
    Across the midline (the mirrored ring) a range starting at column 0 changes the ring's piece
    around the midline, symmetrically on both halves.

  With both directions refined, the biquadratic tensor-product surface is preserved on the product
  of the two preserved intervals, and unchanged outside the band the step touched.
* **Repeated levels** apply to the already-refined range (after one level it spans new indices
  ``first .. first + 2s + 1``), so L levels of a step equal L steps of one level on the same
  design range, and the preserved interval stays ``[first + 1/2, last - 1/2]``.

Parametric coordinates. Every new row carries a float ``row_param`` in design-row space and every new
column a ``col_param`` in design-column space: the same 3/4-1/4 combination of its parents' params
(these are the B-spline's Greville abscissae: a kept point has its integer design index, a level-1
Chaikin point ``k + 1/4`` or ``k + 3/4``, a level-2 one ``k +- 1/8`` ..., all exact binary fractions).
The refined face keeps them as ``Lattice.row_params`` / ``col_params``: they are the (v, u) texture
coordinates of the appearance maps (:mod:`facs_engine.uv`), so a map follows refinement exactly.
Step ranges, blocks, landmarks, creases and the jaw block are written against the design lattice and
resolved through these params:

* a step's design range [a, b] acts on the current indices whose param lies in [a, b];
* a block rows [i1, i2] (cols alike) becomes all new rows with param in [i1 - 1/2, i2 + 1/2): each
  design row owns the parametric interval [i - 1/2, i + 1/2), a partition of the lattice, so the block
  covers the same part of the surface, adjacent blocks stay adjacent (no gap, no overlap), blocks that
  share a row share the new rows around it, and a cut one-row block keeps its two nearest new rows;
* a landmark (row, col) goes to the new row and column whose param is nearest (equal, for a point
  that survives exactly); a tie (the coarse point was cut: its two nearest new points lie at +-d,
  d < 1/2) goes to the lower index (toward the crown / the front midline). Either way the landmark
  stays inside every block it was in, since those blocks own [k - 1/2, k + 1/2) around it;
* an actuator's ``params`` follow a naming convention (:func:`remap_params`): ints under ``row`` /
  ``*_row`` (``col`` / ``*_col``) are design indices -> nearest new index; ``row_weights`` /
  ``col_weights`` (one value per block row / column) are resampled at the new rows' params;
* the jaw's falloffs (counted in rows and columns) are rescaled so the fade reaches full weight at
  the same design row / column (the fade's shape, being index-based, follows the new spacing).

Crease rule. A crease row (the upper-lid margin, whose normals stay sharp) is a *breakpoint* of every
row step: a row range that contains a crease row strictly inside is split there, and the crease row is
kept like a range end. It survives exactly (same points, integer param), so it is still the crease, in
the same place, and the lid's edge still reads as an edge: the lid rows above it (whose quads its
normals use) are refined, the edge itself is not rounded off. Cutting it instead would replace the
edge by two rows at c -+ 1/4 (a rounded margin, with no row on the edge and no symmetric choice of a
new crease row). The same holds for the rows (columns) an actuator's params name (``*_row`` /
``*_col``, e.g. an eyelid's ``margin_row`` and ``opposite_row``): they are feature lines the actuator
measures, so they are kept exactly too (:func:`feature_lines`). The price: the B-spline also changes
on the piece around a breakpoint, as at a range end (documented above).

Poles, midline, cavities. The crown is never part of a polygon (the end rule never needs a point
beyond the range), so it does not move, and row 0 survives when it starts a range: the fan is rebuilt
on the same row-0 ring and stays closed. Midline columns 0 and m-1 can only be range ends, so they
survive with x = 0 exactly, and every Chaikin point between a midline point and an x > 0 point has
x > 0. New points of a row or column step lie on the segments of the coarse polygon (of a two-way
step, inside a coarse bilinear cell), in order, so a fold (mouth, lids, nostrils) is rounded but not
crossed, and no triangle changes orientation.
"""

from __future__ import annotations

import gc
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from .errors import FacsError
from .models.face import FaceRig, Lattice, SubdivisionStep

#: Tolerance on parametric coordinates (they are exact binary fractions; this only absorbs input noise).
TOL = 1e-9


# -- one direction -------------------------------------------------------------------------------------
def _cut_level(pts: np.ndarray, knots: Sequence[int], axis: int) -> tuple[np.ndarray, list[int]]:
    """One corner-cutting level along ``axis`` between consecutive ``knots`` (kept indices, sorted).

    Returns the new array and the knots' new indices.
    """
    k = pts.shape[axis]
    a0, ar = knots[0], knots[-1]
    new_len = k + (ar - a0) + len(knots) - 1  # s segments between two knots become 2s + 1
    shape = list(pts.shape)
    shape[axis] = new_len
    out = np.empty(shape, dtype=np.float64)

    def sl(s: slice) -> tuple:
        idx = [slice(None)] * pts.ndim
        idx[axis] = s
        return tuple(idx)

    out[sl(slice(0, a0 + 1))] = pts[sl(slice(0, a0 + 1))]
    pos = a0
    new_knots = [a0]
    for a, b in zip(knots[:-1], knots[1:]):
        s = b - a
        A = pts[sl(slice(a, b))]
        B = pts[sl(slice(a + 1, b + 1))]
        out[sl(slice(pos + 1, pos + 2 * s, 2))] = 0.75 * A + 0.25 * B
        out[sl(slice(pos + 2, pos + 2 * s + 1, 2))] = 0.25 * A + 0.75 * B
        pos += 2 * s + 1
        out[sl(slice(pos, pos + 1))] = pts[sl(slice(b, b + 1))]
        new_knots.append(pos)
    out[sl(slice(pos + 1, new_len))] = pts[sl(slice(ar + 1, k))]
    return out, new_knots


def chaikin_range(
    points: np.ndarray,
    first: int,
    last: int,
    levels: int = 1,
    *,
    params: np.ndarray | None = None,
    breaks: Iterable[int] = (),
    axis: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Corner cutting of ``points`` (k, ..., 3) along ``axis`` (default 0) on the range ``first..last``.

    The end points ``first`` and ``last`` (and any index in ``breaks`` strictly inside the range) are
    kept; the points between are replaced by Chaikin points, ``levels`` times (see the module docs).

    Returns ``(new_points, new_params)``: the refined array (float64) and the (k',) parametric
    coordinate of every new index, in the coordinates of ``params`` (default: the input indices 0..k-1).
    """
    pts = np.asarray(points, dtype=np.float64)
    k = pts.shape[axis]
    if not (0 <= first < last < k):
        raise FacsError(f"range [{first}, {last}] must satisfy 0 <= first < last <= {k - 1}")
    if levels < 1:
        raise FacsError(f"levels must be >= 1, got {levels}")
    p = np.arange(k, dtype=np.float64) if params is None else np.asarray(params, dtype=np.float64).copy()
    if p.shape != (k,):
        raise ValueError(f"params must have shape ({k},), got {p.shape}")
    knots = sorted({first, last} | {int(b) for b in breaks if first < b < last})
    for _ in range(levels):
        pts, _ = _cut_level(pts, knots, axis)
        p, knots = _cut_level(p, knots, 0)
    return pts, p


# -- the lattice ---------------------------------------------------------------------------------------
def _as_step(step: Any) -> SubdivisionStep:
    return step if isinstance(step, SubdivisionStep) else SubdivisionStep.model_validate(step)


def current_range(params: np.ndarray, first: float, last: float, what: str = "rows") -> tuple[int, int]:
    """The current indices ``(f, l)`` of a design range: the first and last index whose param is in
    ``[first, last]``. Raises FacsError if the range is outside the design lattice."""
    lo, hi = float(params[0]), float(params[-1])
    if first < lo - TOL or last > hi + TOL or not first < last:
        raise FacsError(
            f"{what} [{first:g}, {last:g}] is outside {what} {lo:g}..{hi:g} of the design lattice "
            f"(write first < last, both inside)"
        )
    idx = np.flatnonzero((params >= first - TOL) & (params <= last + TOL))
    if len(idx) < 2:
        raise FacsError(f"{what} [{first:g}, {last:g}] spans fewer than two lattice points")
    return int(idx[0]), int(idx[-1])


def subdivide_lattice(
    half: np.ndarray,
    steps: Iterable[Any],
    *,
    creases: Iterable[int] = (),
    break_cols: Iterable[int] = (),
    row_params: np.ndarray | None = None,
    col_params: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Apply subdivision ``steps`` (SubdivisionStep or dicts ``{rows: [i1, i2], cols: [j1, j2], levels}``)
    to a designed half (n, m, 3).

    Ranges are in design-lattice indices (the coordinates of ``row_params`` / ``col_params``, default
    the input's own indices); ``creases`` (design rows) are kept as breakpoints of row steps and
    ``break_cols`` (design columns) as breakpoints of column steps: they survive exactly.

    Returns ``(new_half (n', m', 3), row_params (n',), col_params (m',))``.
    """
    pts = np.asarray(half, dtype=np.float64)
    if pts.ndim != 3 or pts.shape[2] != 3 or pts.shape[0] < 2 or pts.shape[1] < 3:
        raise FacsError(f"a designed half is an (n >= 2, m >= 3, 3) array, got shape {pts.shape}")
    n, m, _ = pts.shape
    rp = np.arange(n, dtype=np.float64) if row_params is None else np.asarray(row_params, dtype=np.float64)
    cp = np.arange(m, dtype=np.float64) if col_params is None else np.asarray(col_params, dtype=np.float64)
    creases = sorted(set(int(c) for c in creases))
    break_cols = sorted(set(int(c) for c in break_cols))
    steps = [_as_step(s) for s in steps]
    # Check every range first (design ranges are bounded by the design lattice, which refinement keeps).
    for s in steps:
        if s.cols is not None:
            current_range(cp, *s.cols, what="cols")
        if s.rows is not None:
            current_range(rp, *s.rows, what="rows")
    for s in steps:
        if s.cols is not None:
            f, l = current_range(cp, *s.cols, what="cols")
            _guard(pts.shape[0] * (pts.shape[1] + (l - f) * (2**s.levels - 1)))
            breaks = _surviving(cp, break_cols)
            pts, cp = chaikin_range(pts, f, l, s.levels, params=cp, breaks=breaks, axis=1)
            # Midline columns can only be kept range ends; make the invariant explicit.
            pts[:, 0, 0] = 0.0
            pts[:, -1, 0] = 0.0
        if s.rows is not None:
            f, l = current_range(rp, *s.rows, what="rows")
            _guard((pts.shape[0] + (l - f) * (2**s.levels - 1)) * pts.shape[1])
            pts, rp = chaikin_range(pts, f, l, s.levels, params=rp, breaks=_surviving(rp, creases), axis=0)
    return pts, rp, cp


def _surviving(params: np.ndarray, design: list[int]) -> list[int]:
    """Current indices of the design indices that still exist exactly."""
    out = []
    for c in design:
        d = np.abs(params - c)
        k = int(np.argmin(d))
        if d[k] <= TOL:
            out.append(k)
    return out


def feature_lines(face: FaceRig) -> tuple[list[int], list[int]]:
    """Design rows and columns kept exactly by every refinement: the crease rows, and the rows
    (columns) an actuator's params name (``*_row`` / ``*_col`` ints, e.g. an eyelid's margin rows)."""
    rows = set(face.lattice.creases)
    cols: set[int] = set()
    for mu in face.muscles.values():
        for key, v in mu.params.items():
            if isinstance(v, int) and not isinstance(v, bool):
                if key == "row" or key.endswith("_row"):
                    rows.add(v)
                elif key == "col" or key.endswith("_col"):
                    cols.add(v)
    return sorted(rows), sorted(cols)


def _guard(points: int) -> None:
    """Refuse, before any work, a refinement over the ``points`` limit (a typo in ``levels`` must not
    eat the memory: each level doubles the range)."""
    from .limits import how_to_raise, limits

    if points > limits().points:
        raise FacsError(f"refinement would make {points:,} lattice points; use fewer levels or a smaller range {how_to_raise('points', points)}")


# -- re-indexing ---------------------------------------------------------------------------------------
def nearest_index(params: np.ndarray, value: float) -> int:
    """The index whose param is nearest ``value``; a tie goes to the lower index."""
    d = np.abs(np.asarray(params) - value)
    return int(np.flatnonzero(d <= d.min() + TOL)[0])


def owned(params: np.ndarray, first: float, last: float) -> np.ndarray:
    """Mask of the new indices that design indices ``first..last`` stand for: design index k owns the
    parametric interval [k - 1/2, k + 1/2) (a partition of the lattice, so adjacent blocks stay
    adjacent and blocks that share a design row share the new rows around it)."""
    params = np.asarray(params)
    return (params >= first - 0.5) & (params < last + 0.5)


def map_range(params: np.ndarray, first: float, last: float) -> tuple[int, int]:
    """New ``(first, last)`` of a design block range ``[first, last]``: every new index whose param
    lies in ``[first - 1/2, last + 1/2)`` (see :func:`owned`); never empty."""
    idx = np.flatnonzero(owned(params, first, last))
    if not len(idx):  # only for a range outside the lattice; the checks report it
        k = nearest_index(params, first)
        return k, max(k, nearest_index(params, last))
    return int(idx[0]), int(idx[-1])


def map_falloff(params: np.ndarray, edge: int, new_edge: int, fade: int, inward: int) -> int:
    """A fade of ``fade`` design steps inward from block edge ``edge`` (full weight at ``edge + inward*fade``),
    in steps of the new lattice from the block's new edge index ``new_edge``: the full-weight point stays put."""
    if fade <= 0:
        return 0
    return max(1, abs(nearest_index(params, edge + inward * fade) - new_edge))


def _resample(weights: list, first: int, new_first: int, new_last: int, params: np.ndarray) -> list[float]:
    """A per-row (per-column) list of a block, listed from its first design row, resampled at the new
    block rows' parametric coordinates (linear in between; 0 past the list's end, as actuators read it)."""
    w = np.asarray([float(x) for x in weights] + [0.0])
    x = params[new_first : new_last + 1] - first
    return [float(v) for v in np.interp(x, np.arange(len(w)), w, left=float(w[0]), right=0.0)]


def map_lip_corner(lc, rp: np.ndarray, cp: np.ndarray) -> dict:
    """A jaw's ``lip_corner`` on the new lattice: its margin rows to the nearest new rows, the per-column
    factors resampled at the new columns (from column 0), the fade over the same design rows above."""
    top, bottom = map_range(rp, *lc.rows)

    def cols(factors: list) -> list[float]:
        last = min(nearest_index(cp, len(factors)), len(cp) - 1)
        return _resample(factors, 0, 0, last, cp)

    out = {"rows": [top, bottom], "col_factors": cols(lc.col_factors), "weight": lc.weight,
           "fade_rows": map_falloff(rp, lc.rows[0], top, lc.fade_rows, -1)}
    for key in ("fold_col_factors", "upper_col_factors"):
        if getattr(lc, key) is not None:
            out[key] = cols(getattr(lc, key))
    return out


def remap_params(params: dict, old_block, new_block: dict, rp: np.ndarray, cp: np.ndarray) -> dict:
    """Remap the lattice indices inside an actuator's ``params`` by the naming convention:

    * an int under a key ``row`` or ending in ``_row`` is a design row -> the nearest new row;
      ``col`` / ``*_col`` likewise for columns (``margin_row``, ``opposite_row`` of the eyelid kind);
    * a list under ``row_weights`` (``col_weights``) holds one value per block row (column) from the
      block's first one -> resampled at the new block rows' parametric coordinates.

    Anything else is copied. (Actuator kinds with other index-valued params need their own rule.)
    """
    out = dict(params)
    for key, v in params.items():
        is_int = isinstance(v, int) and not isinstance(v, bool)
        if is_int and (key == "row" or key.endswith("_row")):
            out[key] = nearest_index(rp, v)
        elif is_int and (key == "col" or key.endswith("_col")):
            out[key] = nearest_index(cp, v)
        elif key == "row_weights" and isinstance(v, (list, tuple)):
            out[key] = _resample(list(v), old_block.rows[0], *new_block["rows"], rp)
        elif key == "col_weights" and isinstance(v, (list, tuple)):
            out[key] = _resample(list(v), old_block.cols[0], *new_block["cols"], cp)
    return out


@contextmanager
def _gc_paused():
    """Building millions of small lists makes the cyclic collector run over and over; pause it."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def lattice_rows(half: np.ndarray) -> list[list[tuple[float, float, float]]]:
    """(n, m, 3) array -> ``Lattice.rows`` (lists of (x, y, z) tuples), fast for millions of points."""
    with _gc_paused():
        return [list(map(tuple, row)) for row in np.asarray(half, dtype=np.float64).tolist()]


@dataclass(frozen=True)
class Refinement:
    """A refined face and the parametric coordinates of its lattice.

    face : the refined FaceRig (indices in the new lattice, ``subdivision = []``)
    half : (n', m', 3) float64 refined designed half
    row_params : (n',) design-row coordinate of every new row; col_params : (m',) likewise for columns
    """

    face: FaceRig
    half: np.ndarray
    row_params: np.ndarray
    col_params: np.ndarray

    def point(self, row: float, col: float) -> tuple[int, int]:
        """New (row, col) of a design lattice point (nearest by parametric coordinate)."""
        return nearest_index(self.row_params, row), nearest_index(self.col_params, col)


def refine(face: FaceRig, steps: Iterable[Any] | None = None, *, validate: bool = True) -> Refinement:
    """Refine ``face`` by ``steps`` and remap everything indexed by it.

    ``steps=None`` applies ``face.subdivision``; explicit ``steps`` are applied *instead* of the face's
    own (pass ``[*face.subdivision, *more]`` to do both). The result has ``subdivision = []``.

    ``validate=False`` skips pydantic's per-point validation of the new lattice (for very large
    lattices, where it dominates); the geometry is the same.
    """
    steps = list(face.subdivision if steps is None else steps)
    lat = face.lattice
    half0 = np.asarray(lat.rows, dtype=np.float64)
    keep_rows, keep_cols = feature_lines(face)
    half, rp, cp = subdivide_lattice(half0, steps, creases=keep_rows, break_cols=keep_cols)

    def block(b) -> dict:
        return {"rows": list(map_range(rp, *b.rows)), "cols": list(map_range(cp, *b.cols))}

    creases = sorted({nearest_index(rp, c) for c in lat.creases})
    # Design coordinates of the new rows/columns (the appearance maps' v, u), composed with any the
    # input already had, so a refined face refined again still paints the same skin.
    uv_params = {}
    n0, m0 = half0.shape[:2]
    for key, p, old, count in (("row_params", rp, lat.row_params, n0), ("col_params", cp, lat.col_params, m0)):
        if old is not None or len(p) != count:
            base = np.arange(count, dtype=np.float64) if old is None else np.asarray(old, dtype=np.float64)
            uv_params[key] = [float(x) for x in np.interp(p, np.arange(count), base)]
    landmarks = {
        name: {"row": nearest_index(rp, p.row), "col": nearest_index(cp, p.col)} for name, p in face.landmarks.items()
    }
    muscles = {}
    for name, mu in face.muscles.items():
        d = mu.model_dump(exclude_unset=True)
        d["block"] = nb = block(mu.block)
        if mu.params:
            d["params"] = remap_params(mu.params, mu.block, nb, rp, cp)
        muscles[name] = d
    skin_materials = {name: [block(b) for b in blocks] for name, blocks in face.skin_materials.items()}
    jaw = None
    if face.jaw is not None:
        j = face.jaw
        jaw = j.model_dump(exclude_unset=True)
        jaw["block"] = nb = block(j.block)
        jaw["falloff_rows"] = map_falloff(rp, j.block.rows[0], nb["rows"][0], j.falloff_rows, +1)
        jaw["falloff_bottom_rows"] = map_falloff(rp, j.block.rows[1], nb["rows"][1], j.falloff_bottom_rows, -1)
        jaw["falloff_cols"] = map_falloff(cp, j.block.cols[1], nb["cols"][1], j.falloff_cols, -1)
        if j.lip_corner is not None:
            jaw["lip_corner"] = map_lip_corner(j.lip_corner, rp, cp)

    if validate:
        d = face.model_dump(exclude_unset=True)
        d.pop("subdivision", None)
        d["landmarks"] = landmarks
        d["muscles"] = muscles
        if skin_materials:
            d["skin_materials"] = skin_materials
        if jaw is not None:
            d["jaw"] = jaw
        with _gc_paused():
            # The array itself: the rows validator checks it with numpy (see models.face.PointRows).
            d["lattice"] = {"crown": list(lat.crown), "rows": half, "creases": creases, **uv_params}
            new = FaceRig.model_validate(d)
    else:
        from .models.common import Block
        from .models.face import Jaw, LatticePoint, Muscle

        lattice = Lattice.model_construct(
            {"crown", "rows", "creases", *uv_params},
            crown=lat.crown, rows=lattice_rows(half), creases=creases, **uv_params,
        )
        update: dict[str, Any] = {
            "lattice": lattice,
            "landmarks": {k: LatticePoint(**v) for k, v in landmarks.items()},
            "muscles": {k: Muscle.model_validate(v) for k, v in muscles.items()},
            "skin_materials": {k: [Block.model_validate(b) for b in v] for k, v in skin_materials.items()},
            "subdivision": [],
        }
        if jaw is not None:
            update["jaw"] = Jaw.model_validate(jaw)
        new = face.model_copy(update=update)
    return Refinement(new, half, rp, cp)


def refine_face(face: FaceRig, steps: Iterable[Any] | None = None, *, validate: bool = True) -> FaceRig:
    """A new FaceRig with the refined lattice and every index (blocks, landmarks, creases, jaw block)
    remapped, and ``subdivision = []`` (already applied). ``steps=None`` applies ``face.subdivision``."""
    return refine(face, steps, validate=validate).face


# -- the B-splines the refinement preserves (for tests and tools) ----------------------------------------
def _basis(params: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Piece centre index (T,) and the three weights (T, 3) of the uniform quadratic B-spline of a
    polygon whose points have parametric coordinates ``params``, at design coordinates ``t``.

    The piece centred on point c spans [(p[c-1] + p[c])/2, (p[c] + p[c+1])/2] in design coordinates,
    mapped linearly onto its local u in [0, 1] (for params = 0..k-1 this is the plain uniform B-spline).
    """
    p = np.asarray(params, dtype=np.float64)
    k = len(p)
    if k < 3:
        raise ValueError("a quadratic B-spline needs at least 3 control points")
    knots = (p[:-1] + p[1:]) / 2  # knots[c-1] .. knots[c] is the piece centred on c
    t = np.asarray(t, dtype=np.float64)
    if (t < knots[0] - TOL).any() or (t > knots[-1] + TOL).any():
        raise ValueError(f"t must lie in [{knots[0]:g}, {knots[-1]:g}]")
    c = np.clip(np.searchsorted(knots, t, side="right"), 1, k - 2)
    u = np.clip((t - knots[c - 1]) / (knots[c] - knots[c - 1]), 0.0, 1.0)
    w0 = 0.5 * (1 - u) ** 2
    w2 = 0.5 * u**2
    return c, np.stack([w0, 1.0 - w0 - w2, w2], axis=-1)


def bspline_domain(params: np.ndarray) -> tuple[float, float]:
    """Design-coordinate interval on which the B-spline of a polygon with ``params`` is defined."""
    p = np.asarray(params, dtype=np.float64)
    return float((p[0] + p[1]) / 2), float((p[-2] + p[-1]) / 2)


def bspline_curve(polygon: np.ndarray, t: np.ndarray | int = 64, params: np.ndarray | None = None) -> np.ndarray:
    """The uniform quadratic B-spline of ``polygon`` (k, ..., 3) at design coordinates ``t``.

    ``t`` is an array of coordinates, or an int: that many samples per polygon segment over the whole
    domain. ``params`` are the points' parametric coordinates (default 0..k-1). Returns (T, ..., 3).
    """
    P = np.asarray(polygon, dtype=np.float64)
    p = np.arange(len(P), dtype=np.float64) if params is None else np.asarray(params, dtype=np.float64)
    if np.isscalar(t) or np.ndim(t) == 0:
        a, b = bspline_domain(p)
        t = np.linspace(a, b, int(t) * (len(P) - 2) + 1)
    c, w = _basis(p, t)
    shape = (len(c),) + (1,) * (P.ndim - 1)
    return sum(w[:, i].reshape(shape) * P[c - 1 + i] for i in range(3))


def bspline_surface(
    net: np.ndarray,
    s: np.ndarray,
    t: np.ndarray,
    row_params: np.ndarray | None = None,
    col_params: np.ndarray | None = None,
) -> np.ndarray:
    """The biquadratic tensor-product B-spline of a control net (n, m, 3) at design rows ``s`` (S,)
    and columns ``t`` (T,). Returns (S, T, 3)."""
    N = np.asarray(net, dtype=np.float64)
    rows = bspline_curve(N, np.asarray(s, dtype=np.float64), row_params)  # (S, m, 3)
    return np.swapaxes(bspline_curve(np.swapaxes(rows, 0, 1), np.asarray(t, dtype=np.float64), col_params), 0, 1)
