"""Standalone OpenGL contexts for offscreen rendering: EGL first, OSMesa as the fallback.

EGL comes from glcontext (moderngl's own backend). OSMesa is not a glcontext backend, so a small
ctypes loader creates an OSMesa 4.5 core context, makes it current on a 1x1 buffer (we render into
our own framebuffers) and hands moderngl `OSMesaGetProcAddress` as its function loader.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import json
import os
import subprocess
import sys

import moderngl

from viewer.errors import ContextError

BACKENDS = ("egl", "osmesa")
CHOICES = ("auto",) + BACKENDS
MIN_GL = 410  # OpenGL 4.1 core: tessellation shaders; the most macOS offers
ENV_VAR = "TESSERA_GL_BACKEND"

PACKAGES = {"egl": "libegl1 libegl-mesa0", "osmesa": "libosmesa6"}

# OSMesa attribute tokens (GL/osmesa.h)
_OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS = 0x22, 0x1908, 0x30
_OSMESA_PROFILE, _OSMESA_CORE_PROFILE = 0x33, 0x34
_OSMESA_MAJOR, _OSMESA_MINOR = 0x36, 0x37
_GL_UNSIGNED_BYTE = 0x1401


class _OSMesaLoader:
    """The loader object moderngl expects: load_opengl_function(name) -> address, release()."""

    def __init__(self, major: int = 4, minor: int = 5):
        path = ctypes.util.find_library("OSMesa") or "libOSMesa.so.8"
        try:
            lib = ctypes.CDLL(path)
        except OSError as exc:
            raise ContextError(f"OSMesa: cannot load {path} ({exc})") from None
        lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.restype = ctypes.c_int
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_uint, ctypes.c_int, ctypes.c_int]
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
        lib.OSMesaDestroyContext.argtypes = [ctypes.c_void_p]
        attrs = (ctypes.c_int * 11)(
            _OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS, 24,
            _OSMESA_PROFILE, _OSMESA_CORE_PROFILE, _OSMESA_MAJOR, major, _OSMESA_MINOR, minor, 0,
        )
        self._lib = lib
        self._ctx = lib.OSMesaCreateContextAttribs(attrs, None)
        if not self._ctx:
            raise ContextError(f"OSMesa: could not create an OpenGL {major}.{minor} core context")
        self._buffer = (ctypes.c_ubyte * 4)()  # must outlive the context
        self.make_current()

    def make_current(self) -> None:
        if not self._lib.OSMesaMakeCurrent(self._ctx, self._buffer, _GL_UNSIGNED_BYTE, 1, 1):
            raise ContextError("OSMesa: OSMesaMakeCurrent failed")

    def load_opengl_function(self, name: str) -> int:
        return self._lib.OSMesaGetProcAddress(name.encode()) or 0

    def release(self) -> None:
        if self._ctx:
            self._lib.OSMesaDestroyContext(self._ctx)
            self._ctx = None

    def __enter__(self):  # moderngl's `with ctx:` makes the context current through this
        self.make_current()
        return self

    def __exit__(self, *exc):
        return None


def _create(backend: str) -> moderngl.Context:
    if backend == "egl":
        return moderngl.create_context(standalone=True, backend="egl", require=MIN_GL)
    return moderngl.create_context(standalone=True, require=MIN_GL, context=_OSMesaLoader())


def activate(ctx: moderngl.Context) -> None:
    """Make `ctx` current. moderngl's `with ctx:` does this on entry but unbinds every context
    on exit (glcontext's EGL backend), so we enter and never exit."""
    ctx.__enter__()


def requested_backend(backend: str | None = None) -> str:
    """The backend asked for: the argument, else $TESSERA_GL_BACKEND, else auto."""
    choice = (backend or os.environ.get(ENV_VAR) or "auto").strip().lower()
    if choice not in CHOICES:
        source = "--backend" if backend else ENV_VAR
        raise ContextError(f"{source}={choice!r} is not a GL backend; valid: {', '.join(CHOICES)}")
    return choice


def create_context(backend: str | None = None) -> tuple[moderngl.Context, str]:
    """A standalone context and the name of the backend that gave it (EGL before OSMesa for auto)."""
    choice = requested_backend(backend)
    tried = []
    for name in BACKENDS if choice == "auto" else (choice,):
        try:
            return _create(name), name
        except ContextError as exc:
            tried.append(f"{name}: {exc}")
        except Exception as exc:  # glcontext and moderngl raise bare Exception/ValueError here
            tried.append(f"{name}: {str(exc).strip() or type(exc).__name__}")
    wanted = BACKENDS if choice == "auto" else (choice,)
    pkgs = " ".join(PACKAGES[n] for n in wanted)
    raise ContextError(
        f"no OpenGL {MIN_GL // 100}.{MIN_GL % 100 // 10} context ({'; '.join(tried)}). "
        f"On Debian/Ubuntu install: apt-get install {pkgs}"
    )


def describe(ctx: moderngl.Context) -> dict:
    """What matters about a context for tessera."""
    info = ctx.info
    return {
        "renderer": info.get("GL_RENDERER"),
        "vendor": info.get("GL_VENDOR"),
        "version": info.get("GL_VERSION"),
        "version_code": ctx.version_code,
        "max_samples": ctx.max_samples,
        "tessellation": ctx.version_code >= 400 or "GL_ARB_tessellation_shader" in ctx.extensions,
        "geometry_shaders": ctx.version_code >= 320,
        "compute": ctx.version_code >= 430 or "GL_ARB_compute_shader" in ctx.extensions,
        "max_texture_size": info.get("GL_MAX_TEXTURE_SIZE"),
    }


def probe(backend: str, timeout: float = 60.0) -> dict:
    """Try one backend in a fresh process (EGL and OSMesa are not mixed in one process)."""
    cmd = [sys.executable, "-m", "viewer.context", backend]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"backend": backend, "works": False, "error": f"timed out after {timeout:.0f} s"}
    try:
        return json.loads(proc.stdout.strip().splitlines()[-1])
    except (IndexError, json.JSONDecodeError):
        err = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        return {"backend": backend, "works": False, "error": err}


def _probe_main(backend: str) -> None:
    try:
        ctx, name = create_context(backend)
        report = {"backend": name, "works": True, **describe(ctx)}
        ctx.release()
    except ContextError as exc:
        report = {"backend": backend, "works": False, "error": str(exc)}
    print(json.dumps(report))


if __name__ == "__main__":
    _probe_main(sys.argv[1])
