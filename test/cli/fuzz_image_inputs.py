#!/usr/bin/python3
"""Deterministic mutation fuzzing of the image formats `tsurfaces segment` reads (issue 20).

From a few small valid images made here (a 2D PNG, MetaImage, NRRD, NIfTI 2D and 3D, JPEG and TIFF when
Pillow is present, and a DICOM series directory), writes mutated copies with a fixed seed (byte flips in the header and the body,
truncations, absurd sizes in headers, NaN and infinite pixels, wrong dimensions; for PNG also damage behind
a valid chunk CRC) and runs the tool on each. Every run must end with exit code 0, 1 or 2 (never a signal,
never a timeout); on 1 or 2 the last line of stderr, and only that one, starts with `tsurfaces: `; on
failure no output file is left behind. Exit status 0 when every run keeps the contract.

    /usr/bin/python3 fuzz_image_inputs.py --tool build/tools/tsurfaces/tsurfaces --workdir /tmp/fuzz
"""

import argparse
import collections
import json
import os
import random
import shutil
import struct
import sys
import time
import zlib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fuzz_contract import run_and_check  # noqa: E402

import numpy as np

try:
    import nibabel
except ImportError:  # pragma: no cover - the ctest registration checks for it
    nibabel = None
try:
    from PIL import Image
except ImportError:
    Image = None


# ----------------------------------------------------------------------------------------------------------
# The valid images.


def disk_2d(size=24):
    y, x = np.mgrid[0:size, 0:size]
    return np.where((x - size / 2) ** 2 + (y - size / 2) ** 2 < (size / 3) ** 2, 200, 20).astype(np.uint8)


def ball_3d(size=12):
    z, y, x = np.mgrid[0:size, 0:size, 0:size]
    c = size / 2
    return np.where((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2 < (size / 3) ** 2, 200.0, 20.0).astype(np.float32)


def png_chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png_bytes(pixels):
    height, width = pixels.shape
    raw = b"".join(b"\x00" + pixels[row].tobytes() for row in range(height))
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)) +
            png_chunk(b"tEXt", b"Comment\x00tsurfaces fuzz") + png_chunk(b"IDAT", zlib.compress(raw, 9)) +
            png_chunk(b"IEND", b""))


def mha_bytes(pixels):
    dims = " ".join(str(n) for n in reversed(pixels.shape))
    header = ("ObjectType = Image\nNDims = {}\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
              "ElementSpacing = {}\nOffset = {}\nDimSize = {}\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n"
              ).format(pixels.ndim, " ".join(["1"] * pixels.ndim), " ".join(["0"] * pixels.ndim), dims)
    return header.encode() + pixels.astype("<f4").tobytes()


def nrrd_bytes(pixels):
    header = ("NRRD0004\ntype: float\ndimension: {}\nspace dimension: {}\nsizes: {}\nspace directions: {}\n"
              "space origin: ({})\nendian: little\nencoding: raw\n\n").format(
                  pixels.ndim, pixels.ndim, " ".join(str(n) for n in reversed(pixels.shape)),
                  " ".join("(" + ",".join("1" if i == j else "0" for j in range(pixels.ndim)) + ")"
                           for i in range(pixels.ndim)), ",".join(["0"] * pixels.ndim))
    return header.encode() + pixels.astype("<f4").tobytes()


def nifti_bytes(pixels):
    # Axes x, y(, z) first; the affine flips x and y so that voxel (i, j, k) lies at LPS (i, j, k).
    data = np.ascontiguousarray(np.transpose(pixels.astype(np.float32)))
    affine = np.diag([-1.0, -1.0, 1.0, 1.0])
    image = nibabel.Nifti1Image(data, affine)
    image.header.set_qform(affine, 1)
    image.header.set_sform(affine, 1)
    return image.to_bytes()


def pillow_bytes(pixels, kind):
    import io
    stream = io.BytesIO()
    Image.fromarray(pixels).save(stream, format=kind)
    return stream.getvalue()


def dicom_element(group, element, vr, value):
    """One data element in explicit VR little endian, its value padded to an even length."""
    if len(value) % 2:
        value += b"\0" if vr in (b"UI", b"OB") else b" "
    if vr in (b"OB", b"OW"):
        return struct.pack("<HH2sHI", group, element, vr, 0, len(value)) + value
    return struct.pack("<HH2sH", group, element, vr, len(value)) + value


def dicom_slice(pixels, z, spacing=1.5):
    """A DICOM MR slice of int16 `pixels` at height z * spacing: the Part 10 preamble and meta header, then the
    tags ITK's series reader uses, in explicit VR little endian (the layout a writer of this kind produces)."""
    series = b"1.2.826.0.1.3680043.8.498.77.1"
    instance = series + b"." + str(z + 1).encode()
    mr_storage = b"1.2.840.10008.5.1.4.1.1.4"
    meta = (dicom_element(0x0002, 0x0001, b"OB", b"\0\1") + dicom_element(0x0002, 0x0002, b"UI", mr_storage)
            + dicom_element(0x0002, 0x0003, b"UI", instance)
            + dicom_element(0x0002, 0x0010, b"UI", b"1.2.840.10008.1.2.1"))
    rows, columns = pixels.shape
    data = (dicom_element(0x0008, 0x0016, b"UI", mr_storage) + dicom_element(0x0008, 0x0018, b"UI", instance)
            + dicom_element(0x0008, 0x0060, b"CS", b"MR")
            + dicom_element(0x0020, 0x000D, b"UI", b"1.2.826.0.1.3680043.8.498.77")
            + dicom_element(0x0020, 0x000E, b"UI", series)
            + dicom_element(0x0020, 0x0013, b"IS", str(z + 1).encode())
            + dicom_element(0x0020, 0x0032, b"DS", "0\\0\\{}".format(z * spacing).encode())
            + dicom_element(0x0020, 0x0037, b"DS", b"1\\0\\0\\0\\1\\0")
            + dicom_element(0x0028, 0x0002, b"US", struct.pack("<H", 1))
            + dicom_element(0x0028, 0x0004, b"CS", b"MONOCHROME2")
            + dicom_element(0x0028, 0x0010, b"US", struct.pack("<H", rows))
            + dicom_element(0x0028, 0x0011, b"US", struct.pack("<H", columns))
            + dicom_element(0x0028, 0x0030, b"DS", b"1\\1")
            + dicom_element(0x0028, 0x0100, b"US", struct.pack("<H", 16))
            + dicom_element(0x0028, 0x0101, b"US", struct.pack("<H", 16))
            + dicom_element(0x0028, 0x0102, b"US", struct.pack("<H", 15))
            + dicom_element(0x0028, 0x0103, b"US", struct.pack("<H", 1))
            + dicom_element(0x7FE0, 0x0010, b"OW", pixels.astype("<i2").tobytes()))
    group_length = dicom_element(0x0002, 0x0000, b"UL", struct.pack("<I", len(meta)))
    return b"\0" * 128 + b"DICM" + group_length + meta + data


def dicom_series():
    """The slices of a 12-voxel ball as a DICOM series: {file name: bytes}, named out of spatial order."""
    ball = ball_3d()
    return collections.OrderedDict(
        ("slice-{:02d}.dcm".format((7 * z) % ball.shape[0]), dicom_slice(ball[z], z)) for z in range(ball.shape[0]))


def mutated_dicom_series(slices, rng):
    """A damaged copy of the series and the name of the damage: one to three slices mutated like a file (the
    meta header and tags are the header), or a slice removed or duplicated."""
    damaged = collections.OrderedDict(slices)
    kind = rng.choice(["slices", "slices", "slices", "remove", "duplicate"])
    names = list(damaged)
    if kind == "remove":
        del damaged[rng.choice(names)]
        return kind, damaged
    if kind == "duplicate":
        damaged["copy.dcm"] = damaged[rng.choice(names)]
        return kind, damaged
    kinds = []
    for name in rng.sample(names, rng.randrange(1, 4)):
        data = damaged[name]
        what, damaged[name] = mutate("dicom", data, len(data) - 12 * 12 * 2, None, rng)
        kinds.append(what)
    return "slices:" + "+".join(kinds), damaged


# name: (extension, seed, header length in bytes, bytes, float pixels offset or None)
def valid_images():
    disk = disk_2d()
    ball = ball_3d()
    images = collections.OrderedDict()
    images["png"] = (".png", "12,12", 33, png_bytes(disk), None)
    mha = mha_bytes(disk.astype(np.float32))
    images["mha"] = (".mha", "12,12", len(mha) - disk.size * 4, mha, len(mha) - disk.size * 4)
    nrrd = nrrd_bytes(ball)
    images["nrrd"] = (".nrrd", "6,6,6", len(nrrd) - ball.size * 4, nrrd, len(nrrd) - ball.size * 4)
    if nibabel is not None:
        nii2 = nifti_bytes(disk)
        images["nii2d"] = (".nii", "12,12", 352, nii2, 352)
        nii3 = nifti_bytes(ball)
        images["nii3d"] = (".nii", "6,6,6", 352, nii3, 352)
    if Image is not None:
        images["jpeg"] = (".jpg", "12,12", 200, pillow_bytes(disk, "JPEG"), None)
        images["tiff"] = (".tif", "12,12", 8, pillow_bytes(disk, "TIFF"), None)
    images["dicom"] = ("", "6,6,9", None, dicom_series(), None)
    return images


# ----------------------------------------------------------------------------------------------------------
# Mutations: each takes the valid bytes and a random generator and returns the damaged bytes.


def flip_bytes(data, rng, start, stop, count):
    data = bytearray(data)
    stop = max(start + 1, min(stop, len(data)))
    for _ in range(count):
        data[rng.randrange(start, stop)] ^= rng.randrange(1, 256)
    return bytes(data)


def png_chunks(data):
    chunks, position = [], 8
    while position + 12 <= len(data):
        length = struct.unpack(">I", data[position:position + 4])[0]
        chunks.append((data[position + 4:position + 8], data[position + 8:position + 8 + length]))
        position += 12 + length
    return chunks


def png_join(chunks):
    return b"\x89PNG\r\n\x1a\n" + b"".join(png_chunk(kind, body) for kind, body in chunks)


def png_valid_crc_damage(data, rng):
    """Damage behind valid CRCs: the deflate stream, the IHDR fields, the chunk order."""
    chunks = png_chunks(data)
    choice = rng.randrange(6)
    if choice == 0:  # flip bytes of the compressed stream
        chunks = [(k, flip_bytes(b, rng, 0, len(b), rng.randrange(1, 4)) if k == b"IDAT" else b) for k, b in chunks]
    elif choice == 1:  # absurd or zero width / height, odd bit depth / colour type
        kind, body = chunks[0]
        body = bytearray(body)
        field = rng.randrange(4)
        if field == 0:
            body[0:4] = struct.pack(">I", rng.choice([0, 1, 0x7FFFFFFF, 0xFFFFFFFF, 1000001, 100000]))
        elif field == 1:
            body[4:8] = struct.pack(">I", rng.choice([0, 1, 0x7FFFFFFF, 0xFFFFFFFF, 1000001, 100000]))
        elif field == 2:
            body[8] = rng.choice([0, 3, 5, 7, 16, 32, 255])
        else:
            body[9] = rng.choice([1, 2, 3, 4, 5, 6, 7, 255])
        chunks[0] = (kind, bytes(body))
    elif choice == 2:  # a compressed stream cut short or extended
        chunks = [(k, (b[:rng.randrange(len(b))] if rng.random() < 0.7 else b + b) if k == b"IDAT" else b)
                  for k, b in chunks]
    elif choice == 3:  # filter type bytes out of range (recompressed, so zlib itself is fine)
        kind, body = [(k, b) for k, b in chunks if k == b"IDAT"][0]
        raw = bytearray(zlib.decompress(body))
        raw[rng.randrange(len(raw))] = rng.randrange(5, 256)
        chunks = [(k, zlib.compress(bytes(raw)) if k == b"IDAT" else b) for k, b in chunks]
    elif choice == 4:  # chunks out of order, missing, unknown critical
        what = rng.randrange(4)
        if what == 0:
            chunks = [c for c in chunks if c[0] != b"IEND"]
        elif what == 1:
            chunks = chunks[1:2] + chunks[0:1] + chunks[2:]
        elif what == 2:
            chunks.insert(1, (b"ABCD", b"critical and unknown"))
        else:
            chunks.insert(len(chunks) - 1, (b"PLTE", b"\x00\x01"))
    else:  # a palette image whose palette is wrong
        kind, body = chunks[0]
        body = bytearray(body)
        body[9] = 3
        chunks[0] = (kind, bytes(body))
        if rng.random() < 0.5:
            chunks.insert(1, (b"PLTE", bytes(rng.randrange(256) for _ in range(3 * rng.randrange(1, 300)))))
    return png_join(chunks)


def absurd_header(name, data, rng):
    if name in ("mha", "nrrd"):
        text = data.decode("latin-1")
        key = "DimSize = " if name == "mha" else "sizes: "
        start = text.index(key) + len(key)
        stop = text.index("\n", start)
        ndims = len(text[start:stop].split())
        values = [rng.choice(["0", "-5", "1", "99999999", "4294967297", "1e30", "nan", "3"]) for _ in range(ndims)]
        if rng.random() < 0.3:  # wrong number of sizes
            values = values[:1] if rng.random() < 0.5 else values + ["7", "7"]
        return (text[:start] + " ".join(values) + text[stop:]).encode("latin-1")
    if name.startswith("nii"):
        data = bytearray(data)
        field = rng.randrange(4)
        if field == 0:  # dim[0]
            data[40:42] = struct.pack("<h", rng.choice([0, 1, 4, 5, 7, 8, -1, 300]))
        elif field == 1:  # one of dim[1..3]
            axis = rng.randrange(1, 4)
            data[40 + 2 * axis:42 + 2 * axis] = struct.pack("<h", rng.choice([0, -1, 1, 32767, -32768]))
        elif field == 2:  # pixdim, datatype, vox_offset
            offset = rng.choice([80, 84, 88, 108])
            data[offset:offset + 4] = struct.pack("<f", rng.choice([0.0, -1.0, float("nan"), float("inf"), 1e38]))
        else:
            data[70:72] = struct.pack("<h", rng.choice([0, 1, 3, 255, 1536, 2304, 9999]))
        return bytes(data)
    if name == "dicom":  # rows, columns, bits allocated or samples per pixel
        data = bytearray(data)
        tag = rng.choice([b"\x28\x00\x10\x00US", b"\x28\x00\x11\x00US", b"\x28\x00\x00\x01US",
                          b"\x28\x00\x02\x00US"])
        at = data.find(tag)
        if at > 0:
            data[at + 8:at + 10] = struct.pack("<H", rng.choice([0, 1, 3, 7, 64, 0xFFFF]))
        return bytes(data)
    if name == "png":
        return png_valid_crc_damage(data, rng)
    if name == "jpeg":  # the frame header's height and width
        data = bytearray(data)
        sof = data.find(b"\xff\xc0")
        if sof > 0:
            data[sof + 5:sof + 9] = struct.pack(">HH", rng.choice([0, 1, 65535]), rng.choice([0, 1, 65535]))
        return bytes(data)
    if name == "tiff":  # a value of the first directory: width, length, strip offsets ...
        data = bytearray(data)
        ifd = struct.unpack("<I", data[4:8])[0]
        if ifd + 2 <= len(data):
            entries = struct.unpack("<H", data[ifd:ifd + 2])[0]
            entry = ifd + 2 + 12 * rng.randrange(max(1, entries))
            if entry + 12 <= len(data):
                data[entry + 8:entry + 12] = struct.pack("<I", rng.choice([0, 1, 0xFFFF, 0x7FFFFFFF, 0xFFFFFFFF]))
        return bytes(data)
    return data


def wrong_dimension(name, data, rng):
    if name == "mha":
        return data.replace(b"NDims = 2", b"NDims = " + rng.choice([b"0", b"1", b"3", b"4", b"-2", b"99"]))
    if name == "nrrd":
        return data.replace(b"dimension: 3\n", b"dimension: " + rng.choice([b"0", b"1", b"2", b"4", b"17"]) + b"\n", 1)
    return absurd_header(name, data, rng)


def non_finite_pixels(data, rng, offset):
    pixels = np.frombuffer(data[offset:], dtype="<f4").copy()
    for _ in range(rng.randrange(1, 4)):
        pixels[rng.randrange(pixels.size)] = rng.choice([np.nan, np.inf, -np.inf, 3.4e38])
    return data[:offset] + pixels.tobytes()


def mutate(name, data, header_length, float_offset, rng):
    """One mutated file and the name of the mutation."""
    kinds = ["header-flip", "body-flip", "truncate", "absurd-header", "wrong-dimension", "append"]
    if float_offset is not None:
        kinds.append("non-finite")
    if name == "png":
        kinds += ["valid-crc", "valid-crc"]
    kind = rng.choice(kinds)
    if kind == "header-flip":
        return kind, flip_bytes(data, rng, 0, header_length, rng.randrange(1, 5))
    if kind == "body-flip":
        return kind, flip_bytes(data, rng, 0, len(data), rng.randrange(1, 9))
    if kind == "truncate":
        return kind, data[:rng.randrange(len(data))]
    if kind == "absurd-header":
        return kind, absurd_header(name, data, rng)
    if kind == "wrong-dimension":
        return kind, wrong_dimension(name, data, rng)
    if kind == "append":
        return kind, data + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
    if kind == "valid-crc":
        return kind, png_valid_crc_damage(data, rng)
    return kind, non_finite_pixels(data, rng, float_offset)


# ----------------------------------------------------------------------------------------------------------
# Running the tool.


def write_input(path, data):
    """An input file, or for a series ({file name: bytes}) a directory of files."""
    if isinstance(data, dict):
        os.makedirs(path)
        for name, content in data.items():
            with open(os.path.join(path, name), "wb") as stream:
                stream.write(content)
    else:
        with open(path, "wb") as stream:
            stream.write(data)


def keep_input(path, folder):
    if os.path.isdir(path):
        shutil.copytree(path, os.path.join(folder, os.path.basename(path)))
    else:
        shutil.copy(path, folder)


def remove_input(path):
    if os.path.isdir(path):
        shutil.rmtree(path)
    else:
        os.remove(path)


def run_one(tool, path, seed, out_dir, threshold, timeout):
    """(outcome, detail): outcome is 'exit0', 'exit1', 'exit2' or a violation ('signal', 'timeout', ...)."""
    outputs = [os.path.join(out_dir, n) for n in ("out.vtk", "out.nii.gz", "out.json")]
    command = [tool, "segment", path, "-o", outputs[0], "--label", outputs[1], "--report", outputs[2],
               "--seed", seed, "--threshold", str(threshold), "--quiet", "--threads", "1",
               "--max-deformations", "20"]
    return run_and_check(command, out_dir, timeout)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True, help="the tsurfaces executable")
    parser.add_argument("--workdir", required=True, help="a scratch folder (emptied)")
    parser.add_argument("--files", type=int, default=100, help="mutated files per format")
    parser.add_argument("--seed", type=int, default=20, help="random seed")
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds a run may take")
    parser.add_argument("--formats", default="", help="comma-separated subset (default: all)")
    parser.add_argument("--json", default="", help="write the summary here")
    parser.add_argument("--keep", action="store_true", help="keep every failing input under WORKDIR/failures")
    args = parser.parse_args()

    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    failures_dir = os.path.join(args.workdir, "failures")
    os.makedirs(failures_dir)
    images = valid_images()
    wanted = [f for f in args.formats.split(",") if f] or list(images)
    summary = collections.OrderedDict()
    violations = []
    start = time.time()
    for name in wanted:
        extension, seed, header_length, data, float_offset = images[name]
        rng = random.Random("{}-{}".format(args.seed, name))
        counts = collections.Counter()
        format_start = time.time()
        valid_path = os.path.join(args.workdir, "valid-" + name + extension)
        write_input(valid_path, data)
        outcome, detail = run_one(args.tool, valid_path, seed, os.path.join(args.workdir, "out"), 100, args.timeout)
        if outcome != "exit0":
            violations.append((name, "valid", outcome, "the valid image fails: " + detail))
        for index in range(args.files):
            if name == "dicom":
                kind, mutated = mutated_dicom_series(data, rng)
            else:
                kind, mutated = mutate(name, data, header_length, float_offset, rng)
            path = os.path.join(args.workdir, "{}-{:04d}{}".format(name, index, extension))
            write_input(path, mutated)
            outcome, detail = run_one(args.tool, path, seed, os.path.join(args.workdir, "out"), 100, args.timeout)
            counts[outcome] += 1
            if not outcome.startswith("exit"):
                violations.append((name, "{}-{:04d} ({})".format(name, index, kind), outcome, detail))
                keep_input(path, failures_dir)
            elif args.keep and outcome != "exit0":
                keep_input(path, failures_dir)
            remove_input(path)
        summary[name] = {"files": args.files, "exit0": counts["exit0"], "exit1": counts["exit1"],
                         "exit2": counts["exit2"],
                         "violations": sum(v for k, v in counts.items() if not k.startswith("exit")),
                         "signals": counts["signal"], "timeouts": counts["timeout"],
                         "seconds": round(time.time() - format_start, 2)}
    seconds = time.time() - start
    print("{:<7} {:>6} {:>6} {:>6} {:>6} {:>8} {:>8} {:>8}".format(
        "format", "files", "exit0", "exit1", "exit2", "signals", "others", "seconds"))
    for name, row in summary.items():
        print("{:<7} {:>6} {:>6} {:>6} {:>6} {:>8} {:>8} {:>8}".format(
            name, row["files"], row["exit0"], row["exit1"], row["exit2"], row["signals"],
            row["violations"] - row["signals"], row["seconds"]))
    print("{} runs in {:.1f} s, {} violations".format(sum(r["files"] for r in summary.values()), seconds,
                                                    len(violations)))
    for name, which, outcome, detail in violations[:400]:
        print("VIOLATION {} {}: {}: {}".format(name, which, outcome, detail))
    if args.json:
        with open(args.json, "w") as stream:
            json.dump({"formats": summary, "seconds": round(seconds, 1), "violations": len(violations)}, stream,
                      indent=2)
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
