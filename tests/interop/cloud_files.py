"""Reads PCD and PLY files straight from their bytes with numpy, as their headers declare them.

Independent of armap's C++ readers on purpose: the interop tests compare what PCL and Open3D make
of our files with what the bytes say, so a layout mistake in our writer cannot hide behind the same
mistake in our reader. Only what the tests meet is supported: PCD ascii/binary, PLY
ascii/binary_little_endian/binary_big_endian with scalar vertex properties (list properties and
other elements after the vertices are skipped, as PCL writes them).
"""
import numpy as np

PCD_TYPES = {("F", 4): "f4", ("F", 8): "f8", ("U", 1): "u1", ("U", 2): "u2", ("U", 4): "u4",
             ("I", 1): "i1", ("I", 2): "i2", ("I", 4): "i4"}
PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
             "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
             "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


class Cloud:
    """fields: name -> numpy array (one value per point); types: name -> header type spelling;
    comments: the header's comment lines without their marker."""

    def __init__(self, fields, types, comments, data_format):
        self.fields, self.types, self.comments, self.data_format = fields, types, comments, data_format

    def __len__(self):
        return len(next(iter(self.fields.values()))) if self.fields else 0

    def stamp_tst_us(self):
        for c in self.comments:
            words = c.split()
            if len(words) >= 3 and words[0] == "armap" and words[1] == "stamp_tst_us":
                return int(words[2])
        return None


def read_cloud(path):
    with open(path, "rb") as f:
        data = f.read()
    return read_ply(data) if data.startswith(b"ply") else read_pcd(data)


def _header_lines(data, last_keyword):
    lines, pos = [], 0
    while True:
        end = data.index(b"\n", pos)
        line = data[pos:end].decode("ascii").strip()
        pos = end + 1
        lines.append(line)
        if line.split(" ")[0] == last_keyword:
            return lines, pos


def read_pcd(data):
    lines, body = _header_lines(data, "DATA")
    h, comments = {}, []
    for line in lines:
        if line.startswith("#"):
            comments.append(line[1:].strip())
        elif line:
            key, *values = line.split()
            h[key] = values
    names = h["FIELDS"]
    counts = [int(c) for c in h.get("COUNT", ["1"] * len(names))]
    if any(c != 1 for c in counts):
        raise ValueError("COUNT > 1 is not needed by these tests")
    dtypes = [PCD_TYPES[(t, int(s))] for t, s in zip(h["TYPE"], h["SIZE"])]
    n = int(h["POINTS"][0])
    fmt = h["DATA"][0]
    types = {name: t + s for name, t, s in zip(names, h["TYPE"], h["SIZE"])}
    if fmt == "binary":
        rec = np.frombuffer(data, dtype=np.dtype([(nm, "<" + dt) for nm, dt in zip(names, dtypes)]), count=n,
                            offset=body)
        fields = {nm: rec[nm].copy() for nm in names}
    elif fmt == "ascii":
        rows = [r.split() for r in data[body:].decode("ascii").splitlines() if r.strip()]
        if len(rows) != n:
            raise ValueError("%d ascii rows for POINTS %d" % (len(rows), n))
        fields = {nm: np.array([r[i] for r in rows], dtype=np.float64).astype(dt)
                  for i, (nm, dt) in enumerate(zip(names, dtypes))}
    else:
        raise ValueError("DATA %s: convert it with pcl_convert_pcd_ascii_binary first" % fmt)
    return Cloud(fields, types, comments, fmt)


def read_ply(data):
    lines, body = _header_lines(data, "end_header")
    fmt, comments, elements = None, [], []
    for line in lines[1:]:
        words = line.split()
        if not words:
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "comment":
            comments.append(line[len("comment"):].strip())
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[1:])
    order = "<" if fmt == "binary_little_endian" else ">"
    pos = body
    for name, count, props in elements:
        if any(p[0] == "list" for p in props):
            raise ValueError("element %s: list properties are not needed by these tests" % name)
        dtype = np.dtype([(p[1], order + PLY_TYPES[p[0]]) for p in props])
        if name != "vertex":
            if fmt == "ascii":
                raise ValueError("ascii elements before the vertices are not needed by these tests")
            pos += count * dtype.itemsize
            continue
        types = {p[1]: p[0] for p in props}
        if fmt == "ascii":
            rows = data[pos:].decode("ascii").splitlines()[:count]
            cols = np.array([r.split() for r in rows], dtype=np.float64).reshape(count, len(props))
            fields = {p[1]: cols[:, i].astype(PLY_TYPES[p[0]]) for i, p in enumerate(props)}
        else:
            rec = np.frombuffer(data, dtype=dtype, count=count, offset=pos)
            fields = {p[1]: rec[p[1]].astype(PLY_TYPES[p[0]]) for p in props}
        return Cloud(fields, types, comments, fmt)
    raise ValueError("no vertex element")
