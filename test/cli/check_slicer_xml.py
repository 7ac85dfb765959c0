#!/usr/bin/python3
"""`tsurfaces --xml` against what 3D Slicer does with it (issue 18).

Parses the SlicerExecutionModel description (well-formed XML; an executable with a title, a category, a version
and parameter groups; unique parameter names; the input image at index 0 and the output model at index 1; every
other parameter with a long flag, every name and long flag of letters, digits and underscores as Slicer's
ModuleDescriptionParser demands), then calls the tool the way Slicer calls a command-line module: every
parameter with a default given as `--flag default` (a true boolean as `--flag`), the seed points as repeated
`--seed x,y`, the outputs chosen, and the two positional arguments last, without the word `segment`. That run must
succeed, print Slicer's progress protocol on stdout (<filter-start>, rising <filter-progress> fractions ending at
1, <filter-end>), and write the same label image as the plain `tsurfaces segment` run with
`--estimate-statistics`; with --markups, the same seed as a Slicer markups file in RAS must write it too.

    /usr/bin/python3 check_slicer_xml.py --tool build/tools/tsurfaces/tsurfaces --image test/Input/Disk2D.mha \
        --seed 24,24 --workdir /tmp/slicer
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def slicer_arguments(root, seed, mesh, label, image):
    """The command line Slicer builds from the description: flags with their defaults, then the indexed ones."""
    flagged, indexed = [], {}
    for group in root.findall("parameters"):
        for parameter in group:
            if parameter.tag in ("label", "description"):
                continue
            name = parameter.findtext("name")
            index = parameter.findtext("index")
            flag = parameter.findtext("longflag")
            # Slicer's ModuleDescriptionParser refuses a name or long flag that is not letters, digits and
            # underscores starting with a letter or an underscore (a hyphen made it reject the whole module).
            for what, text in (("name", name), ("longflag", flag)):
                if text is not None and not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", text):
                    fail("{} '{}' of {}: Slicer's parser takes only letters, digits and underscores".format(
                        what, text, parameter.tag))
            if index is not None:
                indexed[int(index)] = {"image": image, "geometry": mesh}[parameter.tag]
            elif parameter.tag == "point":
                flagged += ["--" + flag, seed]
            elif parameter.tag == "image":
                flagged += ["--" + flag, label]
            elif parameter.tag == "boolean":
                if parameter.findtext("default") == "true":
                    flagged.append("--" + flag)
            elif parameter.findtext("default") is not None:
                flagged += ["--" + flag, parameter.findtext("default")]
            else:
                fail("parameter {} has neither an index nor a default".format(name))
    return flagged + [indexed[i] for i in sorted(indexed)]


def check_progress(stdout):
    """Slicer's progress protocol on stdout: <filter-start> with the name, <filter-progress> fractions in [0, 1]
    that never go back and end at 1, then <filter-end> with the name and the time."""
    start, end = stdout.find("<filter-start>"), stdout.find("<filter-end>")
    if start < 0 or end < start:
        fail("Slicer's call printed no <filter-start> ... <filter-end> on stdout")
    if "<filter-name>tsurfaces</filter-name>" not in stdout[start:stdout.find("</filter-start>")]:
        fail("<filter-start> does not name the module")
    fractions = [float(line[len("<filter-progress>"):-len("</filter-progress>")])
                 for line in stdout[start:end].splitlines() if line.startswith("<filter-progress>")]
    if len(fractions) < 3 or fractions != sorted(fractions) or fractions[-1] != 1.0 or not 0.0 <= fractions[0]:
        fail("the <filter-progress> fractions are {}, not a rising run in [0, 1] ending at 1".format(fractions))
    if "<filter-time>" not in stdout[end:]:
        fail("<filter-end> has no <filter-time>")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True)
    parser.add_argument("--image", required=True)
    parser.add_argument("--seed", required=True)
    parser.add_argument("--markups", help="a Slicer markups file (RAS) of the same seed: must give the same labels")
    parser.add_argument("--workdir", required=True)
    args = parser.parse_args()
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)

    described = subprocess.run([args.tool, "--xml"], capture_output=True, text=True, timeout=60)
    if described.returncode != 0:
        fail("--xml exits {}: {}".format(described.returncode, described.stderr))
    try:
        root = ElementTree.fromstring(described.stdout)
    except ElementTree.ParseError as error:
        fail("--xml is not well-formed XML: {}".format(error))
    if root.tag != "executable":
        fail("the root element is <{}>, not <executable>".format(root.tag))
    for field in ("category", "title", "description", "version"):
        if not (root.findtext(field) or "").strip():
            fail("no <{}>".format(field))
    names = [p.findtext("name") for g in root.findall("parameters") for p in g if p.tag not in ("label", "description")]
    if len(names) != len(set(names)) or not all(names):
        fail("parameter names are missing or repeated: {}".format(names))
    indices = sorted(p.findtext("index") for g in root.findall("parameters") for p in g if p.find("index") is not None)
    if indices != ["0", "1"]:
        fail("the indexed parameters are {}, not the input (0) and the mesh (1)".format(indices))

    slicer = os.path.join(args.workdir, "slicer")
    command = [args.tool] + slicer_arguments(root, args.seed, slicer + ".vtk", slicer + "_label.mha", args.image)
    run = subprocess.run(command, capture_output=True, text=True, timeout=300)
    if run.returncode != 0:
        fail("Slicer's call exits {}: {}\n{}".format(run.returncode, " ".join(command), run.stderr))
    check_progress(run.stdout)
    plain = os.path.join(args.workdir, "plain")
    reference = subprocess.run([args.tool, "segment", args.image, "-o", plain + ".vtk", "--label", plain + "_label.mha",
                                "--seed", args.seed, "--estimate-statistics", "--quiet"],
                               capture_output=True, text=True, timeout=300)
    if reference.returncode != 0:
        fail("the plain run exits {}: {}".format(reference.returncode, reference.stderr))
    with open(slicer + "_label.mha", "rb") as a, open(plain + "_label.mha", "rb") as b:
        if a.read() != b.read():
            fail("Slicer's call and the plain run wrote different label images")
    if args.markups:
        # The seed as Slicer saves it, in RAS: the same label image as the LPS flag.
        markups = os.path.join(args.workdir, "markups")
        run = subprocess.run([args.tool, "segment", args.image, "-o", markups + ".vtk", "--label", markups + "_label.mha",
                              "--seeds", args.markups, "--estimate-statistics", "--quiet"],
                             capture_output=True, text=True, timeout=300)
        if run.returncode != 0:
            fail("the run from {} exits {}: {}".format(args.markups, run.returncode, run.stderr))
        with open(markups + "_label.mha", "rb") as a, open(plain + "_label.mha", "rb") as b:
            if a.read() != b.read():
                fail("the RAS markups file and the LPS --seed wrote different label images")
    print("ok: {} parameters; Slicer's call ({} arguments) wrote the plain run's label image".format(
        len(names), len(command) - 1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
