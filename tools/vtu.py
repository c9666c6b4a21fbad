"""Reads the particle frames (.vtu, raw appended binary) that `isph run` writes, into numpy arrays."""
import re
import numpy as np

_TYPES = {"Float64": np.float64, "Float32": np.float32, "Int32": np.int32, "Int64": np.int64, "UInt8": np.uint8}


def read_vtu(path):
    """Returns a dict: 'points' (N, 3) and every point-data array by name."""
    data = open(path, "rb").read()
    start = data.index(b"<AppendedData")
    start = data.index(b"_", start) + 1
    header = data[:start].decode("ascii", "replace")
    arrays = {}
    for m in re.finditer(r'<DataArray type="(\w+)" Name="(\w+)" NumberOfComponents="(\d+)" format="appended" offset="(\d+)"', header):
        kind, name, comps, offset = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        pos = start + offset
        size = int(np.frombuffer(data[pos:pos + 8], dtype=np.uint64)[0])
        values = np.frombuffer(data[pos + 8:pos + 8 + size], dtype=_TYPES[kind])
        arrays[name] = values.reshape(-1, comps) if comps > 1 else values
    arrays["points"] = arrays.pop("Points")
    return arrays
