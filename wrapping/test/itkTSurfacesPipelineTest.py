#!/usr/bin/env python3
# ==========================================================================
#
#   TSurfaces: the Python wrapping end to end, without data files.
#
#   Licensed under the Apache License, Version 2.0 (see LICENSE).
#
# ==========================================================================
"""Phantom -> TSurfaces filters -> mesh and label checks, in 2D and 3D.

Builds the phantoms with numpy (a noisy annulus in 2D, a noisy ball in 3D, and a disk for a shrinking run), runs
TSurfaceInflationSpeedImageFilter, TSurfaceEdgePotentialImageFilter and TSurfaceImageToMeshFilter through ITK's
Python wrapping, and checks

  - the mesh: points and cells, every cell a segment (2D) or a triangle (3D), closed (every point in two
    segments; every edge in two triangles), and its topology (2D: the annulus's two contours; 3D: Euler
    characteristic 2 of the ball's one sphere);
  - the label image: Dice against the phantom's exact mask of at least 0.95 (the C++ tests of the same
    pipeline reach 0.98 in 2D and 0.975 in 3D on blurred phantoms; these are not blurred, only noisy);
  - the enumerations (itk.TSurfacesEnums) as the filters' settings, and seeding from a seed mask and from a
    Python list of points (SetSeedPoints);
  - the input types: the speed and the edge force from every scalar type this ITK wraps for the filters
    (of UC, US, SS, F) agree with those from float.

Run as ITK's module test (wrapping/test/CMakeLists.txt, itk_python_add_test) or directly with the wrapped
ITK's Python path set (docs/python.md). Exits non-zero on the first failed check.
"""

import sys

import numpy as np

import itk

MINIMUM_DICE = 0.95
FAILURES = []


def check(condition, text):
    print(("ok    " if condition else "FAIL  ") + text)
    if not condition:
        FAILURES.append(text)


def grid(shape):
    """Index coordinates of every pixel, axis order z, y, x as numpy keeps them."""
    return np.meshgrid(*[np.arange(n, dtype=np.float64) for n in shape], indexing="ij")


def noisy(mask, inside, outside, sigma, seed):
    rng = np.random.RandomState(seed)
    image = np.where(mask, inside, outside).astype(np.float64)
    return image + rng.normal(0.0, sigma, size=mask.shape)


def annulus(size, inner, outer):
    centre = 0.5 * (size - 1)
    y, x = grid((size, size))
    radius = np.hypot(x - centre, y - centre)
    return (radius >= inner) & (radius <= outer), (radius >= inner + 3) & (radius <= outer - 3)


def ball(size, outer):
    centre = 0.5 * (size - 1)
    z, y, x = grid((size, size, size))
    radius = np.sqrt((x - centre) ** 2 + (y - centre) ** 2 + (z - centre) ** 2)
    return radius <= outer, radius <= outer - 3


def image_of(array, pixel):
    return itk.image_from_array(np.ascontiguousarray(array.astype(pixel)))


def wrapped_input_types(dimension):
    """The scalar input types of the wheels' set that this ITK wraps for both image filters."""
    float_image = itk.Image[itk.F, dimension]
    force_image = itk.Image[itk.CovariantVector[itk.F, dimension], dimension]
    found = []
    for name, itk_type, numpy_type in (("UC", itk.UC, np.uint8), ("US", itk.US, np.uint16),
                                       ("SS", itk.SS, np.int16), ("F", itk.F, np.float32)):
        try:
            image = itk.Image[itk_type, dimension]
            itk.TSurfaceInflationSpeedImageFilter[image, float_image]
            itk.TSurfaceEdgePotentialImageFilter[image, force_image]
        except Exception:  # the type or the instantiation is not wrapped in this ITK
            continue
        found.append((name, itk_type, numpy_type))
    return found


def forces(image, dimension, mean, deviation):
    """The inflation speed and the edge force and potential of `image` (any wrapped scalar type)."""
    image_type = type(image)
    float_image = itk.Image[itk.F, dimension]
    force_image = itk.Image[itk.CovariantVector[itk.F, dimension], dimension]
    speed = itk.TSurfaceInflationSpeedImageFilter[image_type, float_image].New()
    speed.SetInput(image)
    speed.SetIntensityModel(itk.TSurfacesEnums.IntensityModel_Statistics)
    speed.SetMean(mean)
    speed.SetStandardDeviation(deviation)
    speed.SetK(2.5)
    speed.SetSmoothingSigma(1.0)
    speed.Update()
    edge = itk.TSurfaceEdgePotentialImageFilter[image_type, force_image].New()
    edge.SetInput(image)
    edge.SetSigma(1.0)
    edge.Update()
    return speed, edge


def cell_point_ids(mesh):
    """The point identifiers of every cell, read through the wrapped CellInterface."""
    cells = mesh.GetCells()
    result = []
    for index in range(cells.Size()):
        cell = cells.GetElement(index)
        ids = cell.GetPointIdsContainer()
        result.append(tuple(int(ids.GetElement(k)) for k in range(ids.GetSize())))
    return result


def components(number_of_points, cells):
    parent = list(range(number_of_points))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    used = set()
    for cell in cells:
        used.update(cell)
        for a, b in zip(cell, cell[1:]):
            parent[root(a)] = root(b)
    return len({root(i) for i in used})


def check_mesh(mesh, dimension, expected_components, name):
    points = mesh.GetNumberOfPoints()
    cells = cell_point_ids(mesh)
    check(points > 0 and len(cells) == mesh.GetNumberOfCells() and len(cells) > 0,
          f"{name}: mesh of {points} points and {len(cells)} cells")
    check(all(len(cell) == dimension for cell in cells),
          f"{name}: every cell a {'segment' if dimension == 2 else 'triangle'}")
    if dimension == 2:
        uses = np.zeros(points, dtype=np.int64)
        for cell in cells:
            for point in cell:
                uses[point] += 1
        check(bool(np.all(uses == 2)), f"{name}: closed (every point in two segments)")
        found = components(points, cells)
        check(found == expected_components, f"{name}: {found} contours, expected {expected_components}")
    else:
        edges = {}
        for cell in cells:
            for a, b in ((cell[0], cell[1]), (cell[1], cell[2]), (cell[2], cell[0])):
                key = (min(a, b), max(a, b))
                edges[key] = edges.get(key, 0) + 1
        check(all(count == 2 for count in edges.values()), f"{name}: closed (every edge in two triangles)")
        used = {point for cell in cells for point in cell}
        euler = len(used) - len(edges) + len(cells)
        check(euler == 2 * expected_components, f"{name}: Euler characteristic {euler}, expected "
              f"{2 * expected_components}")
        found = components(points, cells)
        check(found == expected_components, f"{name}: {found} surfaces, expected {expected_components}")
    return points, len(cells)


def dice(labels, truth):
    inside = itk.array_from_image(labels) > 0
    overlap = np.count_nonzero(inside & truth)
    return 2.0 * overlap / (np.count_nonzero(inside) + np.count_nonzero(truth))


def segment(name, truth, seed, dimension, shrink=False):
    """Segments a noisy phantom of `truth` given as unsigned char; returns the evolution filter."""
    image = image_of(np.clip(noisy(truth, 200.0, 60.0, 10.0, 17), 0, 255), np.uint8)
    speed, edge = forces(image, dimension, 200.0, 10.0)
    float_image = itk.Image[itk.F, dimension]
    force_image = itk.Image[itk.CovariantVector[itk.F, dimension], dimension]
    evolution = itk.TSurfaceImageToMeshFilter[float_image, force_image].New()
    evolution.SetInput(speed.GetOutput())
    evolution.SetEdgeForceImage(edge.GetOutput())
    evolution.SetEdgePotentialImage(edge.GetPotential())
    if shrink:
        evolution.SetPropagationMode(itk.TSurfacesEnums.PropagationMode_Shrink)
        check(evolution.GetPropagationMode() == itk.TSurfacesEnums.PropagationMode_Shrink,
              f"{name}: PropagationMode_Shrink set")
    else:
        check(evolution.GetPropagationMode() == itk.TSurfacesEnums.PropagationMode_Expand,
              f"{name}: PropagationMode_Expand is the default")
        evolution.SetSeedMask(image_of(seed, np.uint8))
    evolution.Update()
    value = dice(evolution.GetLabelImage(), truth)
    check(value >= MINIMUM_DICE, f"{name}: Dice {value:.4f} against the phantom (at least {MINIMUM_DICE})")
    print(f"      {name}: {evolution.GetDeformationSteps()} deformation steps, converged "
          f"{bool(evolution.GetConverged())}")
    return evolution


def check_input_types(truth, dimension):
    """Speed and edge force from every wrapped scalar input type agree with those from float."""
    values = np.clip(np.round(noisy(truth, 200.0, 60.0, 10.0, 5)), 0, 255)
    results = {}
    for name, _, numpy_type in wrapped_input_types(dimension):
        speed, edge = forces(image_of(values, numpy_type), dimension, 200.0, 10.0)
        results[name] = (itk.array_from_image(speed.GetOutput()).copy(), itk.array_from_image(edge.GetOutput()).copy())
    print(f"      {dimension}D input types wrapped: {' '.join(results)}")
    check("F" in results, f"{dimension}D: the filters are wrapped for float input")
    reference = results.get("F")
    for name, (speed, force) in results.items():
        if name == "F" or reference is None:
            continue
        check(np.array_equal(speed, reference[0]) and np.allclose(force, reference[1], atol=1e-6),
              f"{dimension}D: speed and edge force from {name} input equal those from float")


def check_seed_points(truth):
    """SetSeedPoints from a Python list of itk.Point (a std::vector< itk::Point< double, 2 > > in C++), the README's
    way of seeding: the annulus grown from one point inside the ring."""
    image = image_of(np.clip(noisy(truth, 200.0, 60.0, 10.0, 17), 0, 255), np.uint8)
    speed, edge = forces(image, 2, 200.0, 10.0)
    evolution = itk.TSurfaceImageToMeshFilter[itk.Image[itk.F, 2], itk.Image[itk.CovariantVector[itk.F, 2], 2]].New()
    evolution.SetInput(speed.GetOutput())
    evolution.SetEdgeForceImage(edge.GetOutput())
    evolution.SetEdgePotentialImage(edge.GetPotential())
    point = itk.Point[itk.D, 2]()
    point[0], point[1] = 31.5, 13.5  # (x, y): 18 from the centre, inside the ring 12..24
    evolution.SetSeedPoints([point])
    evolution.SetSeedRadius(2.0)
    evolution.Update()
    value = dice(evolution.GetLabelImage(), truth)
    check(value >= MINIMUM_DICE, f"2D annulus from SetSeedPoints([itk.Point]): Dice {value:.4f} (at least "
          f"{MINIMUM_DICE})")
    check_mesh(evolution.GetOutput(), 2, 2, "2D annulus from a seed point")


def main():
    print(f"ITK {itk.Version.GetITKVersion()}")
    for value in ("PropagationMode_Expand", "PropagationMode_Shrink", "IntensityModel_Statistics",
                  "IntensityModel_Threshold"):
        check(hasattr(itk.TSurfacesEnums, value), f"itk.TSurfacesEnums.{value} exists")

    truth, seed = annulus(64, 12.0, 24.0)
    check_input_types(truth, 2)
    evolution = segment("2D annulus", truth, seed, 2)
    check_mesh(evolution.GetOutput(), 2, 2, "2D annulus")
    check_seed_points(truth)

    disk, _ = annulus(64, -1.0, 20.0)
    evolution = segment("2D disk, shrinking", disk, None, 2, shrink=True)
    check_mesh(evolution.GetOutput(), 2, 1, "2D disk, shrinking")

    truth, seed = ball(40, 13.0)
    check_input_types(truth, 3)
    evolution = segment("3D ball", truth, seed, 3)
    check_mesh(evolution.GetOutput(), 3, 1, "3D ball")

    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
