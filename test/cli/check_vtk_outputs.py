#!/usr/bin/env python3
"""The tool's files as VTK reads them, its rendered view and its overlay pictures (issue 18, item 2).

    check_vtk_outputs.py --tool build/tools/tsurfaces/tsurfaces --disk test/Input/Disk2D.mha --workdir DIR

Writes an ellipsoid in an oblique, anisotropic 3D image, segments it into .vtp, .stl, .ply and .vtk, and reads every
file back with VTK's own readers (Debian's python3-vtk9): the points and triangles must be the report's `nodes` and
`elements`, the points those of the .vtk file, the .vtp's normals outward, the model id present; `approximate`
reads the binary .vtp back (and refuses a cut one in one line). Then `--render` under
xvfb-run must give a picture of at least 1024 x 512 with the surface's colour in both views; the 2D and 3D overlays
must be at least 512 pixels on their larger side; and the rendering's errors must come before the run (2D input, a
picture that is not a PNG, no display). Exits 77 (skipped) without python3-vtk9.
"""
import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:
    print("SKIP: python3-vtk9 is not installed")
    sys.exit(77)

from check_support import FAILURES, check  # noqa: E402  (beside this script)


def write_ellipsoid(path):
    """A 40 x 36 x 30 unsigned-char MetaImage, spacing 0.9 x 1.1 x 1.3, rotated 0.4 rad about z, origin (5, -3, 2):
    an ellipsoid of value 200 (semi-axes 11, 9, 8 mm) in 50. Returns its physical centre."""
    size = (40, 36, 30)
    spacing = (0.9, 1.1, 1.3)
    origin = (5.0, -3.0, 2.0)
    angle = 0.4
    direction = ((math.cos(angle), -math.sin(angle), 0.0), (math.sin(angle), math.cos(angle), 0.0), (0.0, 0.0, 1.0))
    centre_index = ((size[0] - 1) / 2.0, (size[1] - 1) / 2.0, (size[2] - 1) / 2.0)
    voxels = bytearray()
    for k in range(size[2]):
        for j in range(size[1]):
            for i in range(size[0]):
                # Offsets in the image's own axes, in mm.
                u = (i - centre_index[0]) * spacing[0]
                v = (j - centre_index[1]) * spacing[1]
                w = (k - centre_index[2]) * spacing[2]
                inside = (u / 11.0) ** 2 + (v / 9.0) ** 2 + (w / 8.0) ** 2 <= 1.0
                voxels.append(200 if inside else 50)
    # MetaImage's TransformMatrix lists the direction matrix column by column.
    matrix = " ".join(str(direction[row][column]) for column in range(3) for row in range(3))
    header = (
        "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
        f"TransformMatrix = {matrix}\nOffset = {' '.join(map(str, origin))}\n"
        f"ElementSpacing = {' '.join(map(str, spacing))}\nDimSize = {' '.join(map(str, size))}\n"
        "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n"
    )
    with open(path, "wb") as out:
        out.write(header.encode("ascii"))
        out.write(bytes(voxels))
    centre = [origin[row] + sum(direction[row][c] * centre_index[c] * spacing[c] for c in range(3)) for row in range(3)]
    return centre


def run(tool, arguments, environment=None):
    return subprocess.run([tool] + arguments, capture_output=True, text=True, env=environment, timeout=300)


def read_back(path):
    extension = os.path.splitext(path)[1]
    reader = {
        ".vtp": vtk.vtkXMLPolyDataReader,
        ".stl": vtk.vtkSTLReader,
        ".ply": vtk.vtkPLYReader,
        ".vtk": vtk.vtkPolyDataReader,
    }[extension]()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def points_of(poly_data):
    return vtk_to_numpy(poly_data.GetPoints().GetData()).astype(float)


def png_size(path):
    with open(path, "rb") as picture:
        head = picture.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    return struct.unpack(">II", head[16:24])


def surface_coloured_fraction(path, left, right):
    """The fraction of the picture's columns [left, right) whose pixels have the surface's golden colour."""
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(height, width, -1)[:, left:right, :3]
    red, green, blue = (pixels[..., c].astype(int) for c in range(3))
    golden = (red > 120) & (red > green) & (green > blue + 40)
    return golden.mean()


def check_meshes(tool, image, centre, work):
    seed = ",".join(f"{c:.6f}" for c in centre)
    files = {}
    for extension in (".vtk", ".vtp", ".stl", ".ply"):
        mesh = os.path.join(work, "ellipsoid" + extension)
        report = os.path.join(work, "ellipsoid" + extension + ".json")
        result = run(tool, ["segment", image, "-o", mesh, "--threshold", "125", "--seed", seed, "--report", report, "-q"])
        check(result.returncode == 0, f"segment -o {mesh} exited {result.returncode}: {result.stderr.strip()}")
        if result.returncode != 0:
            return
        with open(report) as text:
            files[extension] = (read_back(mesh), json.load(text))
    reference = points_of(files[".vtk"][0])
    for extension, (poly_data, report) in files.items():
        check(report["genus"] == 0 and report["components"] == 1, f"{extension}: the ellipsoid is not one sphere")
        check(
            poly_data.GetNumberOfPolys() == report["elements"],
            f"{extension}: {poly_data.GetNumberOfPolys()} triangles read back, the report says {report['elements']}",
        )
        check(
            poly_data.GetNumberOfPoints() == report["nodes"],
            f"{extension}: {poly_data.GetNumberOfPoints()} points read back, the report says {report['nodes']}",
        )
        points = points_of(poly_data)
        if extension in (".vtp", ".ply"):
            # The same points in the same order as the .vtk file (to its 12 digits; .ply stores floats).
            tolerance = 1e-9 if extension == ".vtp" else 1e-4
            check(
                points.shape == reference.shape and abs(points - reference).max() <= tolerance * max(1.0, abs(reference).max()),
                f"{extension}: the points are not those of the .vtk file",
            )
        if extension == ".vtp":
            # VTK 9.1's PLY writer writes no normals (vtkPLYWriter.h says so); STL's are per facet, which the reader
            # does not return.
            normals = poly_data.GetPointData().GetNormals()
            check(normals is not None, f"{extension}: no point normals")
            if normals is not None:
                outward = ((vtk_to_numpy(normals) * (points - points.mean(axis=0))).sum(axis=1) > 0).mean()
                check(outward > 0.99, f"{extension}: only {outward:.3f} of the normals point outward")
        centroid = points.mean(axis=0)
        check(
            math.dist(centroid, centre) < 0.5,
            f"{extension}: the surface's centroid {centroid} is not the ellipsoid's physical centre {centre}",
        )
    model = files[".vtp"][0].GetCellData().GetArray("model")
    check(model is not None and model.GetRange() == (1.0, 1.0), ".vtp: the cells' model id is not 1")
    vtp_text = open(os.path.join(work, "ellipsoid.vtp"), "rb").read(400)
    check(b"vtkZLibDataCompressor" in vtp_text, ".vtp: not compressed with zlib")


def check_contours(tool, disk, work):
    mesh = os.path.join(work, "disk.vtp")
    report = os.path.join(work, "disk.json")
    overlay = os.path.join(work, "disk.png")
    result = run(tool, ["segment", disk, "-o", mesh, "--threshold", "100", "--seed", "24,24", "--report", report,
                        "--overlay", overlay, "-q"])
    check(result.returncode == 0, f"2D segment exited {result.returncode}: {result.stderr.strip()}")
    if result.returncode != 0:
        return
    poly_data = read_back(mesh)
    with open(report) as text:
        values = json.load(text)
    check(
        poly_data.GetNumberOfLines() == values["elements"] and poly_data.GetNumberOfPoints() == values["nodes"],
        f"2D .vtp: {poly_data.GetNumberOfLines()} lines and {poly_data.GetNumberOfPoints()} points, the report says "
        f"{values['elements']} and {values['nodes']}",
    )
    size = png_size(overlay)
    check(size is not None and max(size) >= 512, f"the 2D overlay is {size}, under 512 pixels")
    # approximate reads the binary .vtp back (VTK's reader, in a child process): the disk's one contour.
    approximated = os.path.join(work, "disk-approximated.json")
    result = run(tool, ["approximate", mesh, "-o", os.path.join(work, "disk-approximated.vtk"), "--report",
                        approximated, "-q"])
    check(result.returncode == 0, f"approximate of the binary .vtp exited {result.returncode}: {result.stderr.strip()}")
    if result.returncode == 0:
        with open(approximated) as text:
            values = json.load(text)
        check(values["dimension"] == 2 and values["components"] == 1 and values["holes"] == 0,
              f"approximate of the disk's .vtp: {values['components']} objects, {values['holes']} holes")
    cut = os.path.join(work, "disk-cut.vtp")
    with open(mesh, "rb") as whole, open(cut, "wb") as part:
        part.write(whole.read(os.path.getsize(mesh) // 2))
    result = run(tool, ["approximate", cut, "-o", os.path.join(work, "disk-cut.vtk")])
    check(result.returncode == 1 and len(result.stderr.strip().splitlines()) == 1,
          f"a cut .vtp: exit {result.returncode}, stderr {result.stderr.strip()!r}")
    result = run(tool, ["segment", disk, "-o", os.path.join(work, "disk.ply"), "--threshold", "100", "--seed", "24,24"])
    check(result.returncode == 1 and "cannot be written as .ply" in result.stderr, "2D contours as .ply were not refused")


def check_rendering(tool, image, centre, disk, work):
    seed = ",".join(f"{c:.6f}" for c in centre)
    picture = os.path.join(work, "render.png")
    overlay = os.path.join(work, "overlay3d.png")
    xvfb = shutil.which("xvfb-run")
    check(xvfb is not None, "xvfb-run is missing (Debian's xvfb)")
    if xvfb is not None:
        result = subprocess.run(
            [xvfb, "-a", tool, "segment", image, "-o", os.path.join(work, "render.vtk"), "--threshold", "125",
             "--seed", seed, "--render", picture, "--overlay", overlay, "-q"],
            capture_output=True, text=True, timeout=300)
        check(result.returncode == 0, f"--render under xvfb-run exited {result.returncode}: {result.stderr.strip()}")
        if result.returncode == 0:
            size = png_size(picture)
            check(size is not None and size[0] >= 1024 and size[1] >= 512, f"the rendered picture is {size}")
            if size is not None:
                alone = surface_coloured_fraction(picture, 0, size[0] // 2)
                with_slices = surface_coloured_fraction(picture, size[0] // 2, size[0])
                check(alone > 0.05, f"the surface covers {alone:.3f} of the left view")
                check(with_slices > 0.002, f"the surface covers {with_slices:.4f} of the view with the slices")
            size = png_size(overlay)
            check(size is not None and max(size) >= 512, f"the 3D overlay is {size}, under 512 pixels")
    # Refused before the run: a 2D image, a picture that is not a PNG (usage, 2), no display (failure, 1).
    result = run(tool, ["segment", disk, "-o", os.path.join(work, "r2.vtk"), "--threshold", "100", "--seed", "24,24",
                        "--render", os.path.join(work, "r2.png")])
    check(result.returncode == 2 and "--render draws a 3D surface" in result.stderr, "--render on a 2D image: " +
          result.stderr.strip())
    result = run(tool, ["segment", image, "-o", os.path.join(work, "r3.vtk"), "--threshold", "125", "--seed", seed,
                        "--render", os.path.join(work, "r3.jpg")])
    check(result.returncode == 2 and "does not end in .png" in result.stderr, "--render r3.jpg: " + result.stderr.strip())
    environment = dict(os.environ)
    environment.pop("DISPLAY", None)
    leftover = os.path.join(work, "r4.vtk")
    result = run(tool, ["segment", image, "-o", leftover, "--threshold", "125", "--seed", seed, "--render",
                        os.path.join(work, "r4.png")], environment)
    check(result.returncode == 1 and "needs an X display" in result.stderr, "--render without a display: " +
          result.stderr.strip())
    check(not os.path.exists(leftover), "--render without a display left its mesh behind")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tool", required=True)
    parser.add_argument("--disk", required=True, help="test/Input/Disk2D.mha")
    parser.add_argument("--workdir", required=True)
    arguments = parser.parse_args()
    os.makedirs(arguments.workdir, exist_ok=True)
    image = os.path.join(arguments.workdir, "ellipsoid.mha")
    centre = write_ellipsoid(image)
    check_meshes(arguments.tool, image, centre, arguments.workdir)
    check_contours(arguments.tool, arguments.disk, arguments.workdir)
    check_rendering(arguments.tool, image, centre, arguments.disk, arguments.workdir)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("OK: .vtp, .stl, .ply and .vtk read back by VTK with the report's counts; rendering and overlays checked")
    return 0


if __name__ == "__main__":
    sys.exit(main())
