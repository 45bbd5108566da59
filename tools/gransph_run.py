#!/usr/bin/env python3
"""Read a gransph run directory into numpy arrays.

Usage: tools/gransph_run.py RUN_DIR     prints what the run holds

As a module (tools/ on sys.path):

    import gransph_run
    run = gransph_run.Run("output/sic")
    h = run.histories                    # Table: h["time_s"], h["kinetic_J_per_m"]; raw h["kinetic"]
    p = run.probes["rear_anvil"]         # Table: p["shear_stress_Pa"]
    f = run.frame(-1)                    # Frame: f.time_s, f.points_m (n, 3), f["pressure"] (n,)
    run.bodies                           # setup.toml's bodies: name, material, model, particle range
    run.bands                            # gransph bands' report (None if it has not run)

What a run holds is cases/README.md's "Outputs of a run" and "Band analysis". Tables keep the files'
column names and add each with its SI unit appended ("time" -> "time_s"); either name reads the
same array. Columns already named with their unit (the band report's "time_s") are kept.

Frames are VTK XML PolyData (.vtp, src/io/vtk_writer.cpp: VTK's writer in binary mode with zlib
compression). They are read with VTK's Python bindings when importable, else by the XML parser
here, which handles inline and appended data, base64 or raw, zlib-compressed or not, UInt32 or
UInt64 headers, and ascii arrays. `Frame.read(path, reader="xml"|"vtk")` chooses one.
No pandas needed; `Table.to_pandas()` gives a DataFrame when pandas is importable.
"""
import base64
import csv
import json
import math
import os
import re
import sys
import xml.etree.ElementTree as ET
import zlib

import numpy as np

# Units of the run's CSV columns (cases/README.md "Outputs of a run"): per unit thickness in plane strain.
COLUMN_UNITS = {
    "time": "s", "dt": "s", "step": "",
    "kinetic": "J_per_m", "strain": "J_per_m", "internal": "J_per_m", "total": "J_per_m",
    "boundary_work": "J_per_m", "contact_work": "J_per_m",
    "momentum_x": "kg_m_per_s_per_m", "momentum_y": "kg_m_per_s_per_m",
    "angular_momentum": "kg_m2_per_s_per_m", "closest_contact": "spacings",
    # probes (cases/README.md "Pressure-shear plate impact"): stresses compression and anvil drag positive
    "normal_stress": "Pa", "shear_stress": "Pa", "normal_velocity": "m_per_s", "shear_velocity": "m_per_s",
    # gransph profile
    "position": "m",
}

# Units of the frames' point arrays (src/io/vtk_writer.cpp and cases/README.md "Opening the output in
# ParaView"; the state variables of the laws in cases/materials/README.md). Label form.
FIELD_UNITS = {
    "velocity": "m/s", "acceleration": "m/s^2", "stress": "Pa", "pressure": "Pa", "von_mises": "Pa",
    "density": "kg/m^3", "mass": "kg/m", "smoothing_length": "m", "internal_energy": "J/kg",
    "body_id": "", "material_id": "", "active_set": "", "eta": "", "gamma1": "", "gamma2": "",
    "mu": "", "phi1": "Pa", "phi2": "Pa", "plastic_strain": "", "plastic_volume": "",
    "temperature": "K",
}
# What each field is, for a colour bar's label.
FIELD_NAMES = {
    "velocity": "speed |v|", "acceleration": "|acceleration|", "stress": "stress",
    "pressure": "pressure -tr(sigma)/3", "von_mises": "von Mises stress", "density": "density",
    "mass": "mass per unit thickness", "smoothing_length": "smoothing length",
    "internal_energy": "specific internal energy", "body_id": "body", "material_id": "material",
    "active_set": "active set of the return", "eta": "relative density eta",
    "gamma1": "distortion plastic shear strain gamma1", "gamma2": "consolidation plastic strain gamma2",
    "mu": "friction coefficient mu", "phi1": "distortion yield function phi1",
    "phi2": "cap yield function phi2", "plastic_strain": "equivalent plastic strain",
    "plastic_volume": "plastic volume ln(eta0/eta)", "temperature": "temperature",
}
STRESS_COMPONENTS = ("xx", "yy", "zz", "xy", "yz", "xz")  # the writer's order of the 6 components


def unit_suffix(unit):
    """'m/s' -> 'm_per_s', 'kg/m^3' -> 'kg_per_m3': the form a column name carries."""
    return unit.replace("/", "_per_").replace("^", "").replace(" ", "_")


class Table(dict):
    """Columns as numpy arrays, under the file's names and under name_unit (both the same array)."""

    def __init__(self, columns, units=None, path=None):
        super().__init__()
        self.path = path
        self.raw_names = list(columns)
        self.unit_names = []
        units = COLUMN_UNITS if units is None else units
        for name, a in columns.items():
            self[name] = a
            u = units.get(name, "")
            # a name already ending in a unit (band report: time_s, radius_m) stays as it is
            full = f"{name}_{u}" if u and not name.endswith("_" + u) else name
            if full != name:
                self[full] = a
            self.unit_names.append(full)

    @property
    def rows(self):
        return len(next(iter(self.values()))) if self else 0

    def to_pandas(self):
        import pandas as pd
        return pd.DataFrame({n: self[n] for n in self.unit_names})


def read_csv(path, units=None):
    """A CSV with a header row as a Table; numeric columns as float arrays, others as str arrays.
    Lines starting with '#' are comments."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#")) if r]
    if not rows:
        return Table({}, units, path)
    head, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(head):
        vals = [r[k] if k < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) if v != "" else math.nan for v in vals], dtype=float)
        except ValueError:
            cols[name] = np.array(vals, dtype=str)
    return Table(cols, units, path)


def _read_json(path):
    with open(path) as f:
        return json.load(f)


def read_toml(path):
    """setup.toml (and case files): tomllib when there (Python >= 3.11), else a reader for the
    subset gransph writes (key = value, [table], [[array of tables]], # comments)."""
    try:
        import tomllib
        with open(path, "rb") as f:
            return tomllib.load(f)
    except ImportError:
        pass
    out = {}
    cur = out
    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines:
        line = re.sub(r"\s+#.*$", "", line.strip()) if not line.strip().startswith("#") else ""
        if not line:
            continue
        m = re.match(r"^\[\[(.+)\]\]$", line)
        if m:
            cur = {}
            out.setdefault(m.group(1).strip(), []).append(cur)
            continue
        m = re.match(r"^\[(.+)\]$", line)
        if m:
            cur = out.setdefault(m.group(1).strip(), {})
            continue
        k, v = (s.strip() for s in line.split("=", 1))
        cur[k] = json.loads(v)  # strings, numbers, booleans and arrays of them read as JSON
    return out


# ---- VTK XML -------------------------------------------------------------------------------

_VTK_TYPES = {"Float64": "<f8", "Float32": "<f4", "Int64": "<i8", "Int32": "<i4", "Int16": "<i2", "Int8": "i1",
              "UInt64": "<u8", "UInt32": "<u4", "UInt16": "<u2", "UInt8": "u1"}


def _b64len(nbytes):
    return 4 * ((nbytes + 2) // 3)


class _Decoder:
    """Decodes one DataArray's bytes under the file's header_type, compressor and byte order."""

    def __init__(self, root_attrib):
        self.big = root_attrib.get("byte_order", "LittleEndian") == "BigEndian"
        self.htype = np.dtype(_VTK_TYPES[root_attrib.get("header_type", "UInt32")])
        if self.big:
            self.htype = self.htype.newbyteorder(">")
        self.zlib = root_attrib.get("compressor", "") == "vtkZLibDataCompressor"
        if root_attrib.get("compressor", "") not in ("", "vtkZLibDataCompressor"):
            raise ValueError("unsupported compressor " + root_attrib["compressor"])

    def header_bytes(self, first):
        """Bytes of the header given its first word (the block count, or the byte count)."""
        hs = self.htype.itemsize
        return (3 + int(first)) * hs if self.zlib else hs

    def from_header_and_data(self, header, data):
        h = np.frombuffer(header, dtype=self.htype)
        if not self.zlib:
            return data[: int(h[0])]
        nb = int(h[0])
        sizes = h[3:3 + nb].astype(np.int64)
        out, pos = [], 0
        for s in sizes:
            out.append(zlib.decompress(data[pos:pos + s]))
            pos += s
        return b"".join(out)

    def data_bytes(self, header):
        h = np.frombuffer(header, dtype=self.htype)
        return int(h[3:3 + int(h[0])].sum()) if self.zlib else int(h[0])

    def inline_base64(self, text):
        """Binary inline: the header and the data are two base64 strings, one after the other."""
        text = "".join(text.split())
        hs = self.htype.itemsize
        if not self.zlib and not text[:_b64len(hs)].endswith("="):
            # uncompressed: VTK encodes the length word and the data as one base64 stream
            whole = base64.b64decode(text)
            return whole[hs:hs + int(np.frombuffer(whole[:hs], dtype=self.htype)[0])]
        first = np.frombuffer(base64.b64decode(text[:_b64len(hs)])[:hs], dtype=self.htype)[0]
        hl = _b64len(self.header_bytes(first))
        header = base64.b64decode(text[:hl])[: self.header_bytes(first)]
        data = base64.b64decode(text[hl:hl + _b64len(self.data_bytes(header))])
        return self.from_header_and_data(header, data)

    def appended_raw(self, blob, offset):
        hs = self.htype.itemsize
        first = np.frombuffer(blob[offset:offset + hs], dtype=self.htype)[0]
        hb = self.header_bytes(first)
        header = blob[offset:offset + hb]
        return self.from_header_and_data(header, blob[offset + hb:offset + hb + self.data_bytes(header)])

    def appended_base64(self, text, offset):
        return self.inline_base64(text[offset:])


def _parse_array(el, dec, appended):
    dtype = np.dtype(_VTK_TYPES[el.get("type")])
    if dec.big:
        dtype = dtype.newbyteorder(">")
    ncomp = int(el.get("NumberOfComponents", "1"))
    fmt = el.get("format", "ascii")
    if fmt == "ascii":
        a = np.array((el.text or "").split(), dtype=float).astype(dtype)
    elif fmt == "binary":
        a = np.frombuffer(dec.inline_base64(el.text or ""), dtype=dtype)
    elif fmt == "appended":
        kind, blob = appended
        off = int(el.get("offset"))
        raw = dec.appended_raw(blob, off) if kind == "raw" else dec.appended_base64(blob, off)
        a = np.frombuffer(raw, dtype=dtype)
    else:
        raise ValueError(f"unsupported DataArray format {fmt!r}")
    a = a.astype(dtype.newbyteorder("="), copy=True)
    return a.reshape(-1, ncomp) if ncomp > 1 else a


def read_vtp_xml(path):
    """(points (n, 3), {name: array}) of a .vtp's first Piece, by parsing its XML."""
    with open(path, "rb") as f:
        blob = f.read()
    appended = None
    cut = blob.find(b"<AppendedData")
    if cut >= 0:
        start = blob.index(b">", cut) + 1
        enc = re.search(rb'encoding="(\w+)"', blob[cut:start]).group(1).decode()
        under = blob.index(b"_", start) + 1  # the data starts after the marker '_'
        end = blob.rfind(b"</AppendedData>")
        if enc == "raw":
            appended = ("raw", blob[under:end])
        else:
            appended = ("base64", "".join(blob[under:end].decode("ascii").split()))
        blob = blob[:cut] + b"</VTKFile>"
    root = ET.fromstring(blob)
    dec = _Decoder(root.attrib)
    piece = root.find("PolyData/Piece")
    n = int(piece.get("NumberOfPoints"))
    pts = _parse_array(piece.find("Points/DataArray"), dec, appended).reshape(n, 3)
    arrays = {}
    for el in piece.findall("PointData/DataArray"):
        arrays[el.get("Name")] = _parse_array(el, dec, appended)
    return pts, arrays


def vtk_available():
    try:
        import vtkmodules.vtkIOXML  # noqa: F401
        return True
    except ImportError:
        return False


def read_vtp_vtk(path):
    """(points (n, 3), {name: array}) of a .vtp through VTK's reader."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    poly = r.GetOutput()
    if poly.GetNumberOfPoints() == 0 and not os.path.exists(path):
        raise FileNotFoundError(path)
    pts = vtk_to_numpy(poly.GetPoints().GetData()).astype(float).reshape(-1, 3)
    pd = poly.GetPointData()
    arrays = {}
    for k in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(k)
        arrays[a.GetName()] = np.array(vtk_to_numpy(a))
    return pts, arrays


class Frame:
    """One frame: time_s, points_m (n, 3), arrays under the writer's names (frame["pressure"]);
    frame.with_units() gives them as name_unit ("pressure_Pa")."""

    def __init__(self, path, time_s, points, arrays):
        self.path, self.time_s, self.points_m, self.arrays = path, time_s, points, arrays

    @classmethod
    def read(cls, path, time_s=math.nan, reader="auto"):
        if reader == "vtk" or (reader == "auto" and vtk_available()):
            pts, arrays = read_vtp_vtk(path)
        else:
            pts, arrays = read_vtp_xml(path)
        return cls(path, time_s, pts, arrays)

    @property
    def particles(self):
        return len(self.points_m)

    def __getitem__(self, name):
        return self.arrays[name]

    def __contains__(self, name):
        return name in self.arrays

    def names(self):
        return list(self.arrays)

    def with_units(self):
        out = {}
        for n, a in self.arrays.items():
            u = unit_suffix(FIELD_UNITS.get(n, ""))
            out[f"{n}_{u}" if u else n] = a
        return out

    def scalar(self, name):
        """A scalar per particle: a scalar array as it is, a vector's magnitude ("velocity"),
        a component ("velocity_x", "stress_xy"), or "stress" as the von Mises stress."""
        if name in self.arrays:
            a = self.arrays[name]
            if a.ndim == 1:
                return a.astype(float)
            if name == "stress":
                return self.arrays["von_mises"].astype(float)
            return np.linalg.norm(a, axis=1)
        base, _, comp = name.rpartition("_")
        if base in self.arrays and self.arrays[base].ndim == 2:
            a = self.arrays[base]
            if a.shape[1] == 6 and comp in STRESS_COMPONENTS:
                return a[:, STRESS_COMPONENTS.index(comp)].astype(float)
            if comp in ("x", "y", "z"):
                return a[:, "xyz".index(comp)].astype(float)
        raise KeyError(f"{name}: not in the frame (it has {', '.join(self.arrays)})")


def read_pvd(path):
    """[(time_s, absolute .vtp path)] of a .pvd series, in time order."""
    root = ET.parse(path).getroot()
    base = os.path.dirname(os.path.abspath(path))
    out = [(float(d.get("timestep")), os.path.join(base, d.get("file"))) for d in root.iter("DataSet")]
    return sorted(out, key=lambda x: x[0])


class Run:
    """A run directory of `gransph run` (cases/README.md "Outputs of a run"); every part is read when
    first asked for, and is None when the run does not hold it."""

    def __init__(self, path):
        if not os.path.isdir(path):
            raise FileNotFoundError(f"{path}: not a directory")
        self.path = path
        self._cache = {}

    def _file(self, *parts):
        p = os.path.join(self.path, *parts)
        return p if os.path.exists(p) else None

    def _cached(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    @property
    def summary(self):
        """summary.json as a dict (None: the run did not finish)."""
        p = self._file("summary.json")
        return self._cached("summary", lambda: _read_json(p) if p else None)

    @property
    def setup(self):
        p = self._file("setup.toml")
        return self._cached("setup", lambda: read_toml(p) if p else None)

    @property
    def bodies(self):
        """setup.toml's bodies, each a dict with name, id, material, model, dx, first_particle,
        particles and slice (the particle range as a Python slice)."""
        s = self.setup or {}
        out = []
        for b in s.get("bodies", []):
            b = dict(b)
            b["slice"] = slice(int(b["first_particle"]), int(b["first_particle"]) + int(b["particles"]))
            out.append(b)
        return out

    @property
    def sector_copies(self):
        return int((self.setup or {}).get("sector_copies", 1))

    @property
    def axis(self):
        return np.array((self.setup or {}).get("axis", [0.0, 0.0]), dtype=float)

    @property
    def histories(self):
        p = self._file("histories.csv")
        return self._cached("histories", lambda: read_csv(p) if p else None)

    @property
    def probes(self):
        """{probe name (the file's stem): Table}."""
        def make():
            d = self._file("probes")
            if not d:
                return {}
            return {f[:-4]: read_csv(os.path.join(d, f)) for f in sorted(os.listdir(d)) if f.endswith(".csv")}
        return self._cached("probes", make)

    @property
    def pvd(self):
        """The run's .pvd series file (the one .pvd in the directory)."""
        names = sorted(f for f in os.listdir(self.path) if f.endswith(".pvd"))
        return os.path.join(self.path, names[0]) if names else None

    @property
    def frames(self):
        """[(time_s, path)] of the frames, from the .pvd; without one, frames/*.vtp (time unknown)."""
        def make():
            if self.pvd:
                return read_pvd(self.pvd)
            d = self._file("frames")
            files = sorted(f for f in os.listdir(d) if f.endswith(".vtp")) if d else []
            return [(math.nan, os.path.join(d, f)) for f in files]
        return self._cached("frames", make)

    @property
    def frame_times_s(self):
        return np.array([t for t, _ in self.frames])

    def frame(self, k, reader="auto"):
        """Frame number k of the series (negative counts from the end)."""
        t, p = self.frames[k]
        return Frame.read(p, t, reader)

    def profile(self, field="eta"):
        """gransph profile's CSV (RUN_DIR/<field>_profile.csv) or None."""
        p = self._file(f"{field}_profile.csv")
        return read_csv(p) if p else None

    @property
    def bands(self):
        """gransph bands' report: {"report": bands.json, "circles", "angles", "history",
        "collapse", "comparison": Tables}, or None when `gransph bands` has not run."""
        def make():
            p = self._file("bands.json")
            if not p:
                return None
            out = {"report": _read_json(p)}
            for key, name in (("circles", "bands_circles.csv"), ("angles", "band_angles.csv"),
                              ("history", "band_history.csv"), ("collapse", "collapse.csv"),
                              ("comparison", "bands_comparison.csv")):
                f = self._file(name)
                out[key] = read_csv(f, units={}) if f else None
            return out
        return self._cached("bands", make)

    def describe(self):
        """A few lines saying what the run holds."""
        lines = [f"run {self.path}"]
        s = self.summary
        if s:
            lines.append(f"  case {s.get('case')} ({s.get('case_file')}), {s.get('particles')} particles, "
                         f"{s.get('steps')} steps to t = {s.get('simulated_time_s', math.nan):.4g} s, "
                         f"{s.get('frames')} frames, overrides {s.get('overrides')}")
        else:
            lines.append("  no summary.json: the run did not finish")
        for b in self.bodies:
            lines.append(f"  body {b['id']} {b['name']}: {b['material']} ({b['model']}), particles "
                         f"{b['slice'].start}..{b['slice'].stop - 1}, dx {b['dx']:.3g} m")
        if self.setup:
            lines.append(f"  sector copies {self.sector_copies}, axis {self.axis.tolist()} m")
        h = self.histories
        if h is not None:
            lines.append(f"  histories.csv: {h.rows} rows, columns {', '.join(h.unit_names)}")
        for name, t in self.probes.items():
            lines.append(f"  probe {name}: {t.rows} rows, columns {', '.join(t.unit_names)}")
        fr = self.frames
        if fr:
            f = self.frame(-1)
            lines.append(f"  frames: {len(fr)} from t = {fr[0][0]:.4g} s to {fr[-1][0]:.4g} s; the last has "
                         f"{f.particles} particles and arrays {', '.join(f.names())}")
        b = self.bands
        if b:
            r = b["report"]
            lines.append(f"  band report: layer {r.get('layer_body')} ({r.get('layer_material')}), "
                         f"e_t = {r.get('global_tangential_strain')}")
        return "\n".join(lines)


def main(argv):
    if len(argv) != 2 or argv[1].startswith("-"):
        print(__doc__)
        return 2
    print(Run(argv[1]).describe())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
