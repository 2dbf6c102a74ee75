"""Reads a Penumbra HDF5 volume store with h5py alone, as docs/formats.md describes it, and checks
it against the .pvol import of the same SEG-Y (read with numpy from its documented header).

usage: read_store_with_h5py.py STORE_DATASET PVOL_DATASET
"""
import json
import struct
import sys

import h5py
import numpy as np


def fail(message):
    print("read_store_with_h5py: " + message, file=sys.stderr)
    sys.exit(1)


def pvol_voxels(path):
    with open(path, "rb") as f:
        header = f.read(65536)
        if header[:8] != b"PNBRVOL1":
            fail(path + ": not a .pvol")
        voxel_type, = struct.unpack_from("<I", header, 16)
        shape = struct.unpack_from("<3q", header, 24)
        offset, size = struct.unpack_from("<2Q", header, 64)
        f.seek(offset)
        dtype = np.uint8 if voxel_type == 1 else np.float32
        return np.frombuffer(f.read(size), dtype=dtype).reshape(shape)


def expected_levels(shape):
    levels = [tuple(shape)]
    while max(levels[-1]) > 128:
        levels.append(tuple((n + 1) // 2 for n in levels[-1]))
    return levels


def box_mean(fine):
    """2 x 2 x 2 mean, averaging only the voxels that exist at odd edges."""
    padded_shape = tuple(n + n % 2 for n in fine.shape)
    total = np.zeros(padded_shape, dtype=np.float64)
    count = np.zeros(padded_shape, dtype=np.float64)
    total[: fine.shape[0], : fine.shape[1], : fine.shape[2]] = fine
    count[: fine.shape[0], : fine.shape[1], : fine.shape[2]] = 1
    def blocks(a):
        s = a.shape
        return a.reshape(s[0] // 2, 2, s[1] // 2, 2, s[2] // 2, 2).sum(axis=(1, 3, 5))
    return blocks(total) / blocks(count)


store_dir, pvol_dir = sys.argv[1], sys.argv[2]
with h5py.File(store_dir + "/volume.h5", "r") as f:
    a = f.attrs
    if a["format"] != "penumbra-volume-store" or a["version"] != 1:
        fail("format/version attributes: %r %r" % (a["format"], a["version"]))
    if a["axes"] != "inline,crossline,sample":
        fail("axes: %r" % a["axes"])
    shape = tuple(int(n) for n in a["shape"])
    levels = expected_levels(shape)
    if int(a["level_count"]) != len(levels) or sorted(f["levels"].keys(), key=int) != [str(i) for i in range(len(levels))]:
        fail("levels: %r, expected %d" % (list(f["levels"].keys()), len(levels)))
    for i, level_shape in enumerate(levels):
        d = f["levels/%d" % i]
        if d.shape != level_shape or d.attrs["downsampling"] != 2 ** i:
            fail("level %d: shape %r, downsampling %r" % (i, d.shape, d.attrs["downsampling"]))
        brick = int(a["brick_size"])
        if d.chunks != tuple(min(brick, n) for n in level_shape):
            fail("level %d chunks %r" % (i, d.chunks))

    level0 = f["levels/0"][...]
    expected = pvol_voxels(pvol_dir + "/volume.pvol")
    if level0.dtype != expected.dtype or not np.array_equal(level0, expected):
        fail("level 0 differs from the .pvol import")
    if a["voxel_type"] != ("float32" if level0.dtype == np.float32 else "uint8"):
        fail("voxel_type %r" % a["voxel_type"])

    # Amplitudes through the value mapping; the statistics must describe them.
    amplitudes = a["value_offset"] + a["value_scale"] * level0.astype(np.float64)
    if level0.dtype == np.uint8:
        amplitudes = amplitudes.astype(np.float32).astype(np.float64)  # as Penumbra's code table
    s = f["statistics"].attrs
    if s["min"] != amplitudes.min() or s["max"] != amplitudes.max() or s["count"] != amplitudes.size:
        fail("statistics %r against min %r max %r count %d" % (dict(s), amplitudes.min(), amplitudes.max(), amplitudes.size))
    # Summed in another order: 1e-9 of the rms is far above double rounding here.
    rms = np.sqrt(np.mean(amplitudes ** 2))
    if abs(s["mean"] - amplitudes.mean()) > 1e-9 * rms or abs(s["rms"] - rms) > 1e-9 * rms:
        fail("mean/rms %r %r against %r %r" % (s["mean"], s["rms"], amplitudes.mean(), rms))
    histogram = f["statistics/histogram"][...]
    if histogram.sum() != amplitudes.size:
        fail("histogram holds %d values of %d" % (histogram.sum(), amplitudes.size))

    # Each level is the 2 x 2 x 2 mean of the one before: float32 within one float rounding of
    # the double mean (2^-24 relative, 1e-6 of the largest |value| is safe); uint8 the mean
    # rounded half up, exactly.
    for i in range(1, len(levels)):
        fine = f["levels/%d" % (i - 1)][...]
        coarse = f["levels/%d" % i][...]
        mean = box_mean(fine.astype(np.float64))
        if coarse.dtype == np.uint8:
            if not np.array_equal(coarse, np.floor(mean + 0.5).astype(np.uint8)):
                fail("level %d is not the rounded box mean of level %d" % (i, i - 1))
        elif np.max(np.abs(coarse - mean)) > 1e-6 * max(1.0, np.max(np.abs(fine))):
            fail("level %d differs from the box mean of level %d by %g" % (i, i - 1, np.max(np.abs(coarse - mean))))

    # Geometry: the survey JSON equals the dataset's survey.json, and the numeric attributes
    # agree with it.
    survey = json.loads(a["survey_json"])
    with open(store_dir + "/survey.json") as sj:
        if json.load(sj) != survey:
            fail("survey_json differs from survey.json")
    il = survey["inlines"]
    if list(a["inline_range"]) != [il["first"], il["last"], il["step"]]:
        fail("inline_range %r" % list(a["inline_range"]))
    z = survey["z"]
    if list(a["z_axis"]) != [z["start"], z["step"], z["count"]] or a["z_unit"] != z["unit"]:
        fail("z axis %r %r" % (list(a["z_axis"]), a["z_unit"]))
    if a["crs"] != (survey.get("crs") or ""):
        fail("crs %r" % a["crs"])
print("read_store_with_h5py: %s: %s %r, %d levels: as documented" % (store_dir, level0.dtype, shape, len(levels)))

# The XDMF sidecar (for ParaView): every level a uniform grid whose data item names this store's
# dataset with its shape and type, spaced 2^k so that the levels overlay.
import xml.etree.ElementTree as ET
root = ET.parse(store_dir + "/volume.xdmf").getroot()
grids = root.findall("./Domain/Grid")
with h5py.File(store_dir + "/volume.h5", "r") as f:
    if len(grids) != len(f["levels"]):
        fail("volume.xdmf has %d grids for %d levels" % (len(grids), len(f["levels"])))
    for k, grid in enumerate(grids):
        dims = tuple(int(n) for n in grid.find("Topology").get("Dimensions").split())
        item = grid.find("Attribute/DataItem")
        file_name, dataset = item.text.strip().split(":")
        d = f[dataset]
        if file_name != "volume.h5" or dataset != "/levels/%d" % k or dims != d.shape:
            fail("volume.xdmf grid %d: %s %r against %r" % (k, item.text, dims, d.shape))
        precision = int(item.get("Precision"))
        if precision != d.dtype.itemsize or (item.get("NumberType") == "Float") != (d.dtype == np.float32):
            fail("volume.xdmf grid %d: type %s/%d against %s" % (k, item.get("NumberType"), precision, d.dtype))
        spacing = [float(v) for v in grid.findall("Geometry/DataItem")[1].text.split()]
        if spacing != [2.0 ** k] * 3:
            fail("volume.xdmf grid %d spacing %r" % (k, spacing))
print("read_store_with_h5py: volume.xdmf: %d grids, as documented" % len(grids))
