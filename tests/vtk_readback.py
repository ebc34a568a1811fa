"""Reads settle's VTK output with the real VTK library; called by tests/vtk_readback.rs."""
import os
import sys
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read(path):
    reader = vtk.vtkXMLRectilinearGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    assert grid.GetNumberOfCells() > 0, f"{path}: no cells read"
    return grid


def arrays(grid):
    data = grid.GetCellData()
    return {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}


def linear(path):
    grid = read(path)
    assert grid.GetDimensions() == (5, 4, 3), grid.GetDimensions()
    x = vtk_to_numpy(grid.GetXCoordinates())
    assert abs(x[0] - 1.0) < 1e-14 and abs(x[-1] - 3.0) < 1e-14, x
    a = arrays(grid)
    centres = []
    for k in range(2):
        for j in range(3):
            for i in range(4):
                centres.append((1.0 + 0.5 * (i + 0.5), 2.0 + 0.5 * (j + 0.5), 3.0 + 0.5 * (k + 0.5)))
    for n, (cx, cy, cz) in enumerate(centres):
        u = a["velocity"][n]
        assert abs(u[0] - cx) < 1e-12 and abs(u[1] - (10 + cy)) < 1e-12 and abs(u[2] - (100 + cz)) < 1e-12, (n, u)
        assert abs(a["pressure"][n] - (cx + 2 * cy + 3 * cz)) < 1e-12, (n, a["pressure"][n])
        assert abs(a["divergence"][n] - 3.0) < 1e-12, (n, a["divergence"][n])
    # Newtonian water: constant viscosity, |τ| = μ γ̇, yielded wherever strained; the linear field
    # (ghosts included) has D = I, so γ̇ = sqrt(2 D:D) = sqrt(6) in every cell.
    assert (abs(a["viscosity"] - 1e-3) < 1e-15).all(), a["viscosity"]
    assert (abs(a["stress_invariant"] - 1e-3 * a["shear_rate"]) < 1e-15).all()
    assert set(a["yielded"]) <= {0.0, 1.0}
    for n in range(len(centres)):
        assert abs(a["shear_rate"][n] - 6 ** 0.5) < 1e-12, (n, a["shear_rate"][n])
    print(f"linear field: {len(centres)} cells match")


def pvd(path):
    root = ET.parse(path).getroot()
    entries = root.find("Collection").findall("DataSet")
    assert len(entries) >= 2, "initial and final snapshots expected"
    times = sorted({float(e.get("timestep")) for e in entries})
    assert times == sorted(times) and times[0] == 0.0, times
    for e in entries:
        file = os.path.join(os.path.dirname(path), e.get("file"))
        if e.get("part") == "1":
            particles(file)
            continue
        assert e.get("part") == "0", e.get("part")
        grid = read(file)
        a = arrays(grid)
        assert set(a) == {"velocity", "pressure", "divergence", "shear_rate", "viscosity", "stress_invariant", "yielded"}, set(a)
        assert a["velocity"].shape == (grid.GetNumberOfCells(), 3)
    print(f"{len(entries)} snapshots open, times {times}")


def particles(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    n = poly.GetNumberOfPoints()
    assert n > 0 and poly.GetNumberOfVerts() == n, (path, n, poly.GetNumberOfVerts())
    data = poly.GetPointData()
    a = {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i)) for i in range(data.GetNumberOfArrays())}
    assert set(a) == {"diameter", "density", "velocity", "angular_velocity", "force", "torque"}, set(a)
    assert a["velocity"].shape == (n, 3) and (a["diameter"] > 0).all()


def stretched(path):
    """A linear field on a grid stretched along x: the real vertex coordinates (given beside the
    file, one per line) come back, and each cell's u = x lies between its two faces."""
    grid = read(path)
    expected = [float(line) for line in open(path + ".x")]
    x = vtk_to_numpy(grid.GetXCoordinates())
    assert len(x) == len(expected), (len(x), len(expected))
    assert max(abs(a - b) for a, b in zip(x, expected)) < 1e-14, (x, expected)
    widths = x[1:] - x[:-1]
    assert widths.max() / widths.min() > 1.2, widths
    a = arrays(grid)
    nx = len(x) - 1
    for n, u in enumerate(a["velocity"]):
        i = n % nx
        assert x[i] < u[0] < x[i + 1], (n, u[0], x[i], x[i + 1])
        assert abs(a["divergence"][n] - 3.0) < 1e-11, (n, a["divergence"][n])
    print(f"stretched field: {len(a['velocity'])} cells on the real coordinates")


if __name__ == "__main__":
    {"linear": linear, "pvd": pvd, "stretched": stretched}[sys.argv[1]](sys.argv[2])
