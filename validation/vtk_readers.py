#!/usr/bin/env python3
"""Reads every frame of a magbed run folder with VTK's own legacy readers (the readers
ParaView uses for .vtk files) and checks what they see.

    pip install vtk            # VTK's Python wheel (9.x); not needed by cargo or CI
    cargo run --release -- run --end-time 0.1 --out runs/vtk-short
    python3 validation/vtk_readers.py runs/vtk-short

For each particles_*.vtk (vtkUnstructuredGridReader) and fluid_*.vtk
(vtkRectilinearGridReader): the reader reports no error and prints no warning; the point and
cell counts are those of summary.json and the grid; every array named in EXPECTED is there
with its component count and holds finite values only; the points lie inside the column.
Prints one summary line and exits 1 on the first failure. VTK's logger writes the readers'
warnings (a truncated binary block, say) to stderr, so a clean run prints nothing else.
"""

import json
import math
import pathlib
import sys

import vtk

PARTICLE_ARRAYS = {
    "id": 1,
    "radius": 1,
    "velocity": 3,
    "angular_velocity": 3,
    "force": 3,
    "torque": 3,
    "dipole": 3,
    "fluid_voidage": 1,
    "fluid_velocity": 3,
    "reynolds": 1,
    "reynolds_rotation": 1,
}
FLUID_ARRAYS = {"voidage": 1, "pressure": 1, "fluid_velocity": 3, "residual_mass": 1}


class Messages:
    """Collects what VTK would print (errors and warnings) instead of printing it."""

    def __init__(self):
        self.window = vtk.vtkStringOutputWindow()
        vtk.vtkOutputWindow.SetInstance(self.window)
        self.read = 0

    def take(self):
        """What VTK said since the last call."""
        text = self.window.GetOutput()
        new, self.read = text[self.read:], len(text)
        return new


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def check_arrays(path, data, expected, count):
    for name, components in expected.items():
        array = data.GetArray(name)
        if array is None:
            fail(f"{path}: no array {name!r}")
        if array.GetNumberOfComponents() != components:
            fail(f"{path}: {name} has {array.GetNumberOfComponents()} components, not {components}")
        if array.GetNumberOfTuples() != count:
            fail(f"{path}: {name} has {array.GetNumberOfTuples()} tuples, not {count}")
        for t in range(count):
            for c in range(components):
                if not math.isfinite(array.GetComponent(t, c)):
                    fail(f"{path}: {name}[{t}][{c}] is not finite")


def read(reader_type, path):
    reader = reader_type()
    reader.SetFileName(str(path))
    if hasattr(reader, "ReadAllScalarsOn"):  # the legacy readers read only what they are told
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
    reader.Update()
    if reader.GetErrorCode() != 0:
        fail(f"{path}: reader error code {reader.GetErrorCode()}")
    return reader.GetOutput()


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    out = pathlib.Path(sys.argv[1])
    summary = json.loads((out / "summary.json").read_text())
    beads = summary["particles"]
    messages = Messages()
    # Legacy frames (.vtk), or XML ones (.vtu, .vtr) from output.vtk_format = "xml".
    formats = [("vtk", "vtk", vtk.vtkUnstructuredGridReader, vtk.vtkRectilinearGridReader),
               ("vtu", "vtr", vtk.vtkXMLUnstructuredGridReader, vtk.vtkXMLRectilinearGridReader)]
    for p_ext, g_ext, particle_reader, grid_reader in formats:
        particles = sorted(p for p in out.glob(f"particles_*.{p_ext}") if "last_good" not in p.name)
        fluids = sorted(p for p in out.glob(f"fluid_*.{g_ext}") if "last_good" not in p.name)
        if particles:
            break
    if not particles or len(particles) != len(fluids):
        fail(f"{out}: {len(particles)} particle and {len(fluids)} fluid frames")
    # ParaView's file-series index lists every frame, in order, with rising times.
    for index, frames in [(f"particles.{p_ext}.series", particles), (f"fluid.{g_ext}.series", fluids)]:
        listed = json.loads((out / index).read_text())["files"]
        if [f["name"] for f in listed] != [p.name for p in frames]:
            fail(f"{out / index}: lists {[f['name'] for f in listed]}, the folder holds {[p.name for p in frames]}")
        times = [f["time"] for f in listed]
        if any(b <= a for a, b in zip(times, times[1:])):
            fail(f"{out / index}: times not rising: {times}")
    bounds = None
    for path in fluids:
        grid = read(grid_reader, path)
        cells = grid.GetNumberOfCells()
        check_arrays(path, grid.GetCellData(), FLUID_ARRAYS, cells)
        bounds = grid.GetBounds()
        text = messages.take()
        if text.strip():
            fail(f"{path}: VTK said {text.strip()!r}")
    for path in particles:
        cloud = read(particle_reader, path)
        if cloud.GetNumberOfPoints() != beads or cloud.GetNumberOfCells() != beads:
            fail(f"{path}: {cloud.GetNumberOfPoints()} points, {cloud.GetNumberOfCells()} cells, summary says {beads}")
        check_arrays(path, cloud.GetPointData(), PARTICLE_ARRAYS, beads)
        b = cloud.GetBounds()
        for a in range(3):
            if b[2 * a] < bounds[2 * a] or b[2 * a + 1] > bounds[2 * a + 1]:
                fail(f"{path}: points span {b}, the column {bounds}")
        text = messages.take()
        if text.strip():
            fail(f"{path}: VTK said {text.strip()!r}")
    print(f"VTK {vtk.vtkVersion.GetVTKVersion()}: {len(particles)} particle frames (.{p_ext}) of {beads} points "
          f"with {len(PARTICLE_ARRAYS)} arrays and {len(fluids)} fluid frames of {cells} cells with "
          f"{len(FLUID_ARRAYS)} arrays read without an error or a warning; all values finite, "
          f"all points inside the column {bounds}")


if __name__ == "__main__":
    main()
