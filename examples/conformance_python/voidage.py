"""The voidage field of a pack of equal spheres on the fluid grid, with its ghost layer."""

import numpy as np

import spherebox


def coarse_voidage(positions, radius, n_cells, width):
    """eps = 1 - V_solid / V_cell on a grid of n_cells cells of size width from the origin,
    V_solid the exact volume of the spheres in each cell (boundary cells reach to infinity,
    so a sphere sticking out of the grid keeps its whole volume in the grid)."""
    solid = np.zeros(n_cells)
    for c in positions:
        spherebox.add_sphere(solid, c, radius, width)
    return 1.0 - solid / float(np.prod(width))


def linear_weights(n_fine, fine_width, n_coarse, coarse_width):
    """(n_fine, n_coarse) matrix of 1-D linear interpolation from the coarse cell centres
    ((m + 1/2) coarse_width) to the fine cell centres ((i - 1/2) fine_width, i = 1..n_fine),
    the fraction clamped to [0, 1] (beyond the outermost centres: the nearest one)."""
    m = np.zeros((n_fine, n_coarse))
    if n_coarse < 2:
        m[:, 0] = 1.0
        return m
    for i in range(1, n_fine + 1):
        x = (i - 0.5) * fine_width
        s = (x - 0.5 * coarse_width) / coarse_width
        base = min(max(int(np.floor(s)), 0), n_coarse - 2)
        f = min(max(s - base, 0.0), 1.0)
        m[i - 1, base] += 1.0 - f
        m[i - 1, base + 1] += f
    return m


def fill_ghosts(e):
    """Zero-gradient ghosts axis by axis (x, y, z; each ghost plane copies the whole interior
    neighbour plane, ghosts of earlier axes included), then the inlet plane b = 0 set to 1."""
    for axis in range(3):
        first = [slice(None)] * 3
        second = [slice(None)] * 3
        first[axis], second[axis] = 0, 1
        e[tuple(first)] = e[tuple(second)]
        n = e.shape[axis]
        first[axis], second[axis] = n - 1, n - 2
        e[tuple(first)] = e[tuple(second)]
    e[:, 0, :] = 1.0
    return e


def voidage_field(p, positions):
    """The eps array (LI+2, LJ+2, LK+2) of the voidage stage for parameters p."""
    cells = [int(n) for n in p["cells"]]
    spacing = [float(d) for d in p["spacing"]]
    ratio = int(p["cell_ratio"])
    coarse_cells = tuple(n // ratio for n in cells)
    coarse_width = [d * ratio for d in spacing]
    ec = coarse_voidage(np.asarray(positions, float).reshape(-1, 3), float(p["radius"]),
                        coarse_cells, coarse_width)
    if ratio == 1:
        interior = ec
    else:
        mx, my, mz = (linear_weights(cells[a], spacing[a], coarse_cells[a], coarse_width[a])
                      for a in range(3))
        interior = np.einsum("ai,bj,ck,ijk->abc", mx, my, mz, ec)
        # a convex combination of values <= 1 may round a few ulp above 1
        interior = np.where((interior > 1.0) & (interior <= 1.0 + 1e-12), 1.0, interior)
    if not np.all(interior > 0.0):
        bad = np.argwhere(~(interior > 0.0))[0] + 1
        raise ValueError(f"voidage <= 0 in cell {tuple(int(i) for i in bad)}")
    e = np.zeros([n + 2 for n in cells])
    e[1:-1, 1:-1, 1:-1] = interior
    return fill_ghosts(e)
