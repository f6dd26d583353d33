"""manifold3d's verdict on a solid, here or in a helper process.

manifold3d (3.5) holds the GIL while it builds a ``Manifold`` from a mesh, on
both cores: run on a worker thread it still stops every other Python thread
for the whole construction, Blender's interface included (measured: a 10 ms
timer on the main thread late by 190 ms while the level-3 torus was checked;
about 2 s on the 24-disk cluster). A helper process has a GIL of its own, and
the thread that asks it waits on a pipe, which lets ours go.

``in_process`` asks manifold3d here (what a build the caller waits for
uses). ``ask`` asks the helper: one per process, started on first use with
the interpreter running us (in Blender its own Python, ``sys.executable``)
and our ``sys.path``, kept for later solids, closed with ``close`` or at
exit. Where it cannot be started or breaks, ``ask`` answers ``in_process``:
the verdict is the same, only the stall comes back. The helper runs
``in_process`` itself, so both answer alike by construction."""

import atexit
import json
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np

#: the status when manifold3d is not installed
UNCHECKED = "unchecked"


def _points(vertices):
    """The vertices as float32 rows, as manifold3d reads them: beyond
    float32's range a coordinate is infinite, which manifold3d rejects."""
    with np.errstate(over="ignore"):
        return np.ascontiguousarray(vertices, dtype=np.float32).reshape(-1, 3)


def _triangles(triangles, writable=False):
    """The triangles as uint32 rows, as manifold3d reads them (int32 and
    uint32 ones as they are; a negative index wraps, as it does in the
    binding); ``writable``: an array the binding will take."""
    tri = np.ascontiguousarray(triangles).reshape(-1, 3)
    same = tri.dtype in (np.int32, np.uint32) and (tri.flags.writeable or not writable)
    return tri.view(np.uint32) if same else tri.astype(np.uint32)


def in_process(vertices, triangles) -> str:
    """manifold3d's status of the triangles (T, 3) on the vertices (V, 3) as
    one solid (``NoError`` when it takes them), asked in this process."""
    try:
        import manifold3d
    except ImportError:
        return UNCHECKED
    try:
        # the binding takes writable arrays only (it copies them anyway)
        mesh = manifold3d.Mesh(vert_properties=_points(vertices),
                               tri_verts=_triangles(triangles, writable=True))
        return manifold3d.Manifold(mesh).status().name
    except Exception as err:  # manifold3d 4.x raises ManifoldError where 3.x gave a status
        return f"{type(err).__name__}: {err}"


def _message(vertices, triangles):
    """What the helper is sent: a line of the two counts, then the points
    as float32 and the triangles as uint32 (as ``in_process`` converts
    them), row after row."""
    points, tri = _points(vertices), _triangles(triangles)
    return f"{len(points)} {len(tri)}\n".encode(), points, tri


def _read(stream, n, dtype):
    data = np.empty((n, 3), dtype=dtype)
    view = memoryview(data.reshape(-1)).cast("B") if n else b""
    done = 0
    while done < len(view):
        got = stream.readinto(view[done:])
        if not got:
            raise EOFError("the asking process closed the pipe")
        done += got
    return data


def serve(inp=None, out=None):
    """The helper's loop: one solid in, its status out as a line, until the
    asking process closes the pipe."""
    inp = inp or sys.stdin.buffer
    out = out or sys.stdout.buffer
    while True:
        head = inp.readline()
        if not head:
            return
        n_points, n_triangles = (int(x) for x in head.split())
        points = _read(inp, n_points, np.float32)
        triangles = _read(inp, n_triangles, np.uint32)
        out.write(in_process(points, triangles).encode("unicode_escape") + b"\n")
        out.flush()


#: what the helper runs: our ``sys.path``, then this module by the name of
#: the folder it sits in (in Blender the add-on's package is ``bl_ext.…``,
#: a name only Blender sets up), then ``serve``
_CHILD = ("import importlib, json, sys; sys.path[:0] = json.loads(sys.argv[1]); "
          "importlib.import_module(sys.argv[2]).serve()")


class Helper:
    """The helper process and the pipe to it; one question at a time."""

    def __init__(self):
        self.lock = threading.Lock()
        self.process = None
        #: why the helper cannot be used (then ``ask`` answers here), or None
        self.broken = None

    def start(self):
        package = Path(__file__).resolve().parents[1]
        paths = [str(package.parent)] + [p for p in sys.path if p]
        flags = getattr(subprocess, "CREATE_NO_WINDOW", 0)  # no console on Windows
        self.process = subprocess.Popen(
            [sys.executable, "-c", _CHILD, json.dumps(paths), f"{package.name}.core.referee"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, creationflags=flags)

    def ask(self, vertices, triangles) -> str:
        with self.lock:
            # a helper that breaks is started again once; one that breaks as
            # soon as started will not work here
            while self.broken is None:
                fresh = self.process is None or self.process.poll() is not None
                try:
                    if fresh:
                        self.start()
                    return self._exchange(vertices, triangles)
                except (OSError, EOFError, ValueError) as err:
                    self._stop()
                    if fresh:
                        self.broken = f"{type(err).__name__}: {err}"
        return in_process(vertices, triangles)

    def _exchange(self, vertices, triangles):
        head, points, tri = _message(vertices, triangles)
        pipe = self.process.stdin
        for part in (head, points, tri):
            pipe.write(part)  # the arrays are C-contiguous: written from their memory
        pipe.flush()
        line = self.process.stdout.readline()
        if not line:
            raise EOFError(f"the helper process ended (exit status {self.process.wait()})")
        return line.rstrip(b"\n").decode("unicode_escape")

    def pid(self) -> int | None:
        """The helper's process id while it runs."""
        with self.lock:
            running = self.process is not None and self.process.poll() is None
            return self.process.pid if running else None

    def close(self):
        """End the helper process, if one runs; the next ``ask`` starts one."""
        with self.lock:
            self._stop()
            self.broken = None

    def _stop(self):
        if self.process is not None:
            for pipe in (self.process.stdin, self.process.stdout):
                try:
                    pipe.close()
                except OSError:
                    pass
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
            self.process = None


_helper = Helper()
atexit.register(_helper.close)


def ask(vertices, triangles) -> str:
    """manifold3d's status of the triangles as ``in_process`` gives it,
    asked of the helper process (see the module's docstring)."""
    return _helper.ask(vertices, triangles)


def close():
    """End the helper process, if one runs (the next ``ask`` starts one)."""
    _helper.close()


def helper() -> Helper:
    """This process's helper (its process id, why it cannot be used)."""
    return _helper
