"""Reads the grid list of a .vdb file (names, tree types, grid metadata, linear transform)
straight from the file's bytes, for grids pyopenvdb cannot load (Debian's pyopenvdb 10 has no
PointDataGrid). Follows OpenVDB's file layout (io/Archive.cc, io/GridDescriptor.cc,
MetaMap.cc, math/Maps.h): header, file metadata, grid descriptors, then per grid the
compression flags, the grid's metadata and its transform."""

import struct

_VALUE_FORMATS = {
    "bool": "<?", "int32": "<i", "int64": "<q", "float": "<f", "double": "<d",
    "vec3i": "<3i", "vec3s": "<3f", "vec3d": "<3d",
}


class _Reader:
    def __init__(self, data, path):
        self.data, self.pos, self.path = data, 0, path

    def take(self, n):
        if self.pos + n > len(self.data):
            raise ValueError(f"{self.path}: offset {self.pos}: truncated file")
        chunk = self.data[self.pos:self.pos + n]
        self.pos += n
        return chunk

    def unpack(self, fmt):
        values = struct.unpack(fmt, self.take(struct.calcsize(fmt)))
        return values[0] if len(values) == 1 else values

    def string(self):
        return self.take(self.unpack("<I")).decode("utf-8")

    def metamap(self):
        result = {}
        for _ in range(self.unpack("<I")):
            name, type_name = self.string(), self.string()
            size = self.unpack("<I")
            raw = self.take(size)
            if type_name == "string":
                result[name] = raw.decode("utf-8")
            elif type_name in _VALUE_FORMATS:
                values = struct.unpack(_VALUE_FORMATS[type_name], raw)
                result[name] = values[0] if len(values) == 1 else values
            else:
                result[name] = raw
        return result


def readGrids(path):
    """Returns (file metadata, [{name, type, metadata, mapType, scale, translation}])."""
    with open(path, "rb") as f:
        r = _Reader(f.read(), path)
    if r.unpack("<q") != 0x56444220:
        raise ValueError(f"{path}: offset 0: not an OpenVDB file (bad magic)")
    version = r.unpack("<I")
    if version < 222:
        raise ValueError(f"{path}: offset 8: file format {version} is older than 222")
    r.unpack("<II")  # library major, minor
    if not r.unpack("<?"):
        raise ValueError(f"{path}: offset 16: file written without grid offsets")
    r.take(36)  # UUID, as text
    fileMeta = r.metamap()
    grids = []
    for _ in range(r.unpack("<I")):
        name = r.string().split("\x1e")[0]
        gridType = r.string()
        r.string()  # instance parent
        gridPos, _blockPos, endPos = r.unpack("<qqq")
        back = r.pos
        r.pos = gridPos
        r.unpack("<I")  # compression flags
        meta = r.metamap()
        mapType = r.string()
        if mapType in ("ScaleMap", "UniformScaleMap"):  # ScaleMap::read: scale, voxel size
            translation, scale = (0.0, 0.0, 0.0), r.unpack("<3d")
        elif mapType in ("ScaleTranslateMap", "UniformScaleTranslateMap"):
            translation, scale = r.unpack("<3d"), r.unpack("<3d")  # translation first
        else:
            raise ValueError(f"{path}: grid '{name}': transform {mapType} is not a scale map")
        grids.append({"name": name, "type": gridType, "metadata": meta, "mapType": mapType,
                      "scale": scale, "translation": translation})
        r.pos = endPos if endPos > back else back
    return fileMeta, grids
