"""The container side of glTF 2.0 reading: GLB framing, the JSON document, buffers and accessors.

Khronos glTF 2.0 specification: 4.4 (GLB: a 12-byte header, then 8-byte-headed JSON and BIN
chunks), 3.6.2 (buffers, bufferViews with optional byteStride) and 3.6.2.4/3.6.3 (accessors:
componentType, type, count, normalized, sparse substitution). Every read range is checked
against the bytes that exist, so a broken file is a GeometryError naming the file and the
accessor, never a numpy error.
"""

from __future__ import annotations

import base64
import json
import struct
from pathlib import Path

import numpy as np

from ..errors import GeometryError

_COMPONENT = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
_MODES = {0: "points", 1: "lines", 2: "line loops", 3: "line strips", 4: "triangles", 5: "triangle strips",
          6: "triangle fans"}
_GLB_MAGIC = b"glTF"


class _Obj:
    """Read-only attribute view of a glTF JSON object, with pygltflib's field names (None when absent).

    Loading walks the parsed JSON through this view instead of pygltflib.GLTF2.from_json: that
    decoder (dataclasses-json) costs about 1 ms per object, 4 s for a 500-tree forest file."""

    __slots__ = ("_d",)

    def __init__(self, d):
        self._d = d if isinstance(d, dict) else {}

    def __getattr__(self, name):
        return _wrap(self._d.get(name))


def _wrap(v):
    if isinstance(v, dict):
        return _Obj(v)
    if isinstance(v, list):
        return [_wrap(x) for x in v] if any(isinstance(x, dict) for x in v) else v
    return v


class _Document:
    """The top-level glTF object: every array property is a list (empty when absent)."""

    def __init__(self, raw: dict):
        for key in ("buffers", "bufferViews", "accessors", "meshes", "materials", "nodes", "scenes", "skins",
                    "animations", "cameras", "textures", "images"):
            v = raw.get(key) or []
            if not isinstance(v, list):
                raise TypeError(f"'{key}' must be an array, got {type(v).__name__}")
            setattr(self, key, [_wrap(x) if isinstance(x, dict) else _Obj({}) for x in v])
        self.scene = raw.get("scene")


class _Reader:
    """Buffers and accessors of one file, with every read range checked against what exists."""

    def __init__(self, gltf: _Document, where: str, folder: Path, blob: bytes | None):
        self.g, self.where, self.folder, self.blob = gltf, where, folder, blob
        self._buffers: dict[int, bytes] = {}

    def fail(self, what: str):
        raise GeometryError(f"{self.where}: {what}")

    def buffer(self, i: int) -> bytes:
        if i in self._buffers:
            return self._buffers[i]
        if not isinstance(i, int) or not 0 <= i < len(self.g.buffers):
            self.fail(f"buffer {i!r} does not exist (the file has {len(self.g.buffers)} buffers)")
        b = self.g.buffers[i]
        if b.uri is None:
            if self.blob is None:
                self.fail(f"buffer {i} has no uri and the file has no GLB binary chunk")
            data = self.blob
        elif b.uri.startswith("data:"):
            try:
                data = base64.b64decode(b.uri.split(",", 1)[1], validate=False)
            except (IndexError, ValueError) as exc:
                self.fail(f"buffer {i}: bad data uri ({exc})")
        else:
            p = self.folder / b.uri
            try:
                data = p.read_bytes()
            except OSError:
                self.fail(f"buffer {i}: file {b.uri!r} is missing (looked for {p})")
        if b.byteLength is not None and len(data) < b.byteLength:
            self.fail(f"buffer {i} has {len(data)} bytes, but its byteLength says {b.byteLength}")
        self._buffers[i] = data
        return data

    def accessor(self, i, what: str) -> np.ndarray:
        """Accessor i as a (count, width) float64 or integer array."""
        acc_list = self.g.accessors
        if not isinstance(i, int) or not 0 <= i < len(acc_list):
            self.fail(f"{what}: accessor {i!r} does not exist (the file has {len(acc_list)} accessors)")
        a = acc_list[i]
        dtype = _COMPONENT.get(a.componentType)
        width = _WIDTH.get(a.type)
        if dtype is None or width is None or not isinstance(a.count, int) or a.count < 0:
            self.fail(f"{what}: accessor {i} has componentType {a.componentType!r}, type {a.type!r}, "
                      f"count {a.count!r}; valid types are {', '.join(_WIDTH)}")
        size = np.dtype(dtype).itemsize * width
        if a.bufferView is None:
            out = np.zeros((a.count, width), dtype=dtype)
        else:
            raw, stride, offset = self._view(a.bufferView, f"{what} (accessor {i})")
            stride = stride or size
            offset += a.byteOffset or 0
            end = offset + stride * (a.count - 1) + size if a.count else offset
            if end > len(raw):
                self.fail(f"{what}: accessor {i} reads bytes {offset}..{end} of bufferView {a.bufferView}, "
                          f"which has {len(raw)} bytes")
            out = np.ndarray((a.count, width), dtype=np.dtype(dtype).newbyteorder("<"), buffer=raw,
                             offset=offset, strides=(stride, np.dtype(dtype).itemsize)).copy()
        if a.sparse is not None and a.sparse.count:
            s = a.sparse
            idx = self._plain(s.indices.bufferView, s.indices.byteOffset, s.indices.componentType, 1, s.count,
                              f"{what} sparse indices").ravel()
            val = self._plain(s.values.bufferView, s.values.byteOffset, a.componentType, width, s.count,
                              f"{what} sparse values")
            if (idx >= a.count).any():
                self.fail(f"{what}: accessor {i} sparse index {int(idx.max())} is past its count {a.count}")
            out[idx.astype(np.int64)] = val
        if a.normalized and np.issubdtype(dtype, np.integer):
            info = np.iinfo(dtype)
            return np.maximum(out / info.max, -1.0)
        return out.astype(np.float64) if dtype == np.float32 else out

    def _view(self, v, what: str):
        views = self.g.bufferViews
        if not isinstance(v, int) or not 0 <= v < len(views):
            self.fail(f"{what}: bufferView {v!r} does not exist (the file has {len(views)} bufferViews)")
        bv = views[v]
        data = self.buffer(bv.buffer)
        start = bv.byteOffset or 0
        if bv.byteLength is None or start + bv.byteLength > len(data):
            self.fail(f"bufferView {v} covers bytes {start}..{start + (bv.byteLength or 0)} of buffer {bv.buffer}, "
                      f"which has {len(data)} bytes")
        return memoryview(data)[start: start + bv.byteLength], bv.byteStride, 0

    def _plain(self, view, offset, ctype, width, count, what):
        dtype = _COMPONENT.get(ctype)
        if dtype is None:
            self.fail(f"{what}: componentType {ctype!r} is not a glTF component type")
        raw, _, _ = self._view(view, what)
        offset = offset or 0
        n = np.dtype(dtype).itemsize * width * count
        if offset + n > len(raw):
            self.fail(f"{what}: reads bytes {offset}..{offset + n} of bufferView {view}, which has {len(raw)}")
        return np.frombuffer(raw, dtype=np.dtype(dtype).newbyteorder("<"), count=width * count,
                             offset=offset).reshape(count, width)


def _read_container(path: Path) -> tuple[dict, bytes | None]:
    """(parsed JSON, GLB binary chunk or None), checking the GLB framing (spec 4.4)."""
    where = str(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise GeometryError(f"cannot read glTF file {where}: {exc.strerror or exc}") from None
    blob = None
    if data[:4] == _GLB_MAGIC:
        if len(data) < 20:
            raise GeometryError(f"{where}: truncated GLB: {len(data)} bytes, not even a header and a chunk")
        version, length = struct.unpack_from("<II", data, 4)
        if version != 2:
            raise GeometryError(f"{where}: GLB version {version}; only glTF 2.0 is supported")
        if length > len(data):
            raise GeometryError(f"{where}: truncated GLB: the header says {length} bytes, the file has {len(data)}")
        text, pos = None, 12
        while pos + 8 <= length:
            n, kind = struct.unpack_from("<I4s", data, pos)
            if pos + 8 + n > length:
                raise GeometryError(f"{where}: truncated GLB: chunk at byte {pos} needs {n} bytes, "
                                    f"{length - pos - 8} remain")
            body = data[pos + 8: pos + 8 + n]
            if kind == b"JSON" and text is None:
                text = body.decode("utf-8", errors="replace")
            elif kind == b"BIN\x00" and blob is None:
                blob = bytes(body)
            pos += 8 + n  # chunk lengths include their padding
        if text is None:
            raise GeometryError(f"{where}: GLB without a JSON chunk")
    else:
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError:
            raise GeometryError(f"{where} is not a glTF file: neither GLB (magic 'glTF') nor UTF-8 JSON") from None
    try:
        raw = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GeometryError(f"{where} is not a glTF file: invalid JSON at line {exc.lineno} ({exc.msg})") from None
    if not isinstance(raw, dict) or "asset" not in raw:
        raise GeometryError(f"{where} is not a glTF 2.0 file: the JSON has no 'asset' object (required)")
    version = str((raw.get("asset") or {}).get("version", ""))
    if not version.startswith("2"):
        raise GeometryError(f"{where}: asset.version is {version!r}; only glTF 2.0 is supported")
    return raw, blob
