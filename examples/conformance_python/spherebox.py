"""Exact volume of a sphere inside an axis-aligned box.

The box volume is the alternating sum of "orthant" volumes at its eight corners,
W(a, b, c) = |ball of radius R at the origin  and  {x > a, y > b, z > c}|.

For a, b, c >= 0 with the corner inside the ball, the region is bounded by three plane
faces and one spherical triangle.  With the field p/3 (divergence 1) the divergence
theorem gives

    W = (R S - a F_x - b F_y - c F_z) / 3,

where F_x is the area of the face on the plane x = a (the outward normal is -x, and
p.n = -a there), likewise F_y, F_z, and S is the area of the spherical part (p.n = R).

Face x = a: the disk of radius r_a = sqrt(R^2 - a^2) in the (y, z) plane, cut by y > b,
z > c.  Its arc runs from (b, h_ab) to (h_ac, c), h_ab = sqrt(R^2 - a^2 - b^2), over the
angle D_x = pi/2 - asin(b / r_a) - asin(c / r_a); the face is the sector minus the two
triangles between the origin, the corner (b, c) and the arc's ends:

    F_x = r_a^2 D_x / 2 - b h_ab / 2 - c h_ac / 2 + b c.

Spherical part: Gauss-Bonnet with Gaussian curvature 1/R^2.  The edge on x = a is a small
circle whose geodesic curvature is a / (R r_a), of length r_a D_x; the interior angle at
the vertex (a, b, h_ab) between the circles x = a and y = b has tangents (0, h_ab, -b)
and (h_ab, 0, -a), whose cross product has length R h_ab and dot product a b, so the
angle is atan2(R h_ab, a b).  Then

    S = R^2 (t_ab + t_ac + t_bc - pi) - R (a D_x + b D_y + c D_z).

A negative bound is reflected: {x > a} is the whole line minus {x < a}, and by symmetry
W(a, b, c) = 2 W(0, b, c) - W(-a, b, c).  A bound >= R leaves nothing.
"""

import math

import numpy as np


def _positive_orthant(a, b, c, r):
    """W(a, b, c) for a, b, c >= 0."""
    r2 = r * r
    if a * a + b * b + c * c >= r2:
        return 0.0
    h_ab = math.sqrt(max(r2 - a * a - b * b, 0.0))
    h_ac = math.sqrt(max(r2 - a * a - c * c, 0.0))
    h_bc = math.sqrt(max(r2 - b * b - c * c, 0.0))
    ra2 = r2 - a * a
    rb2 = r2 - b * b
    rc2 = r2 - c * c
    # asin(b / r_a) written as atan2(b, h_ab), exact also where a leg is zero
    d_x = 0.5 * math.pi - math.atan2(b, h_ab) - math.atan2(c, h_ac)
    d_y = 0.5 * math.pi - math.atan2(a, h_ab) - math.atan2(c, h_bc)
    d_z = 0.5 * math.pi - math.atan2(a, h_ac) - math.atan2(b, h_bc)
    f_x = 0.5 * ra2 * d_x - 0.5 * b * h_ab - 0.5 * c * h_ac + b * c
    f_y = 0.5 * rb2 * d_y - 0.5 * a * h_ab - 0.5 * c * h_bc + a * c
    f_z = 0.5 * rc2 * d_z - 0.5 * a * h_ac - 0.5 * b * h_bc + a * b
    t_ab = math.atan2(r * h_ab, a * b)
    t_ac = math.atan2(r * h_ac, a * c)
    t_bc = math.atan2(r * h_bc, b * c)
    s = r2 * (t_ab + t_ac + t_bc - math.pi) - r * (a * d_x + b * d_y + c * d_z)
    return (r * s - a * f_x - b * f_y - c * f_z) / 3.0


def orthant_volume(a, b, c, r):
    """Volume of the ball |p| < r in {x > a, y > b, z > c} (bounds relative to the centre)."""
    if a >= r or b >= r or c >= r:
        return 0.0
    # a bound at or below -r cuts nothing; -r and -inf give the same volume
    a, b, c = max(a, -r), max(b, -r), max(c, -r)
    if a < 0.0:
        return 2.0 * orthant_volume(0.0, b, c, r) - orthant_volume(-a, b, c, r)
    if b < 0.0:
        return 2.0 * orthant_volume(a, 0.0, c, r) - orthant_volume(a, -b, c, r)
    if c < 0.0:
        return 2.0 * orthant_volume(a, b, 0.0, r) - orthant_volume(a, b, -c, r)
    return _positive_orthant(a, b, c, r)


def box_volume(center, r, lo, hi):
    """Volume of the sphere (centre, radius r) inside the box [lo, hi] (per axis; +-inf allowed)."""
    total = 0.0
    for i in range(2):
        for j in range(2):
            for k in range(2):
                sign = -1.0 if (i + j + k) % 2 else 1.0
                corner = (
                    (lo, hi)[i][0] - center[0],
                    (lo, hi)[j][1] - center[1],
                    (lo, hi)[k][2] - center[2],
                )
                total += sign * orthant_volume(*corner, r)
    return total


def _bounds_1d(c, r, width, n):
    """The cells along one axis that the sphere reaches, and their bounds relative to c.

    Cell i spans [i width, (i + 1) width]; the first cell reaches down to -inf and the last
    up to +inf, so a sphere sticking out of the grid leaves its outside part in the boundary
    cell.  Returns (first cell, bounds) with len(bounds) = cells + 1, the outer two being
    -r and +r (equivalent to the infinite ones)."""
    first = min(max(int(math.floor((c - r) / width)), 0), n - 1)
    last = min(max(int(math.floor((c + r) / width)), 0), n - 1)
    inner = [(i * width) - c for i in range(first + 1, last + 1)]
    return first, [-r] + inner + [r]


def add_sphere(solid, center, r, width):
    """Adds the sphere's volume, split exactly among the cells of the grid, to solid
    (shape (n_x, n_y, n_z), cells of size width starting at the origin)."""
    n = solid.shape
    firsts, bounds = zip(*(_bounds_1d(center[a], r, width[a], n[a]) for a in range(3)))
    bx, by, bz = bounds
    # orthant volumes at every corner of the lattice of cut planes
    w = np.empty((len(bx), len(by), len(bz)))
    for p, x in enumerate(bx):
        for q, y in enumerate(by):
            for s, z in enumerate(bz):
                w[p, q, s] = orthant_volume(x, y, z, r)
    # box [x_p, x_p+1] x ... = inclusion-exclusion of the corners
    cells = (
        w[:-1, :-1, :-1] - w[1:, :-1, :-1] - w[:-1, 1:, :-1] - w[:-1, :-1, 1:]
        + w[1:, 1:, :-1] + w[1:, :-1, 1:] + w[:-1, 1:, 1:] - w[1:, 1:, 1:]
    )
    i0, j0, k0 = firsts
    solid[i0:i0 + cells.shape[0], j0:j0 + cells.shape[1], k0:k0 + cells.shape[2]] += cells
