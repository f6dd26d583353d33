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
``in_process`` itself, so both answer alike by construction.

Every message on the pipe is framed (a mark, the question's id, its length),
and an answer is taken only for the question asked: whatever else reaches
the pipe (an interpreter's banner on the helper's stdout) makes the helper
broken, never another solid's verdict. A helper that does not answer in a
time scaled to the solid (stopped, stuck) is ended and the answer comes from
here."""

import atexit
import json
import os
import struct
import subprocess
import sys
import threading
from pathlib import Path
from typing import BinaryIO

import numpy as np
from numpy.typing import ArrayLike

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


def in_process(vertices: ArrayLike, triangles: ArrayLike) -> str:
    """manifold3d's status of the triangles (T, 3) on the vertices (V, 3) as
    one solid (``NoError`` when it takes them as they are), asked in this
    process. manifold3d mends some solids as it takes them, silently: it
    drops triangles with a repeated corner and cancels a triangle against
    its reverse. Such a solid is not the one asked about, so the status then
    says so instead of ``NoError``."""
    try:
        import manifold3d
    except ImportError:
        return UNCHECKED
    try:
        # the binding takes writable arrays only (it copies them anyway)
        tri = _triangles(triangles, writable=True)
        solid = manifold3d.Manifold(manifold3d.Mesh(vert_properties=_points(vertices),
                                                    tri_verts=tri))
        status = solid.status().name
    except Exception as err:  # manifold3d 4.x raises ManifoldError where 3.x gave a status
        return f"{type(err).__name__}: {err}"
    if status == "NoError" and solid.num_tri() != len(tri):
        return f"MendedTriangles: it keeps {solid.num_tri()} of {len(tri)} triangles"
    return status


#: the start of every message either way: a helper's stdout with anything
#: else on it (an interpreter's banner, a library's print) is a broken helper
MAGIC = b"BMA1"
#: a question: MAGIC, its id, the counts of points and triangles; then the
#: points as float32 and the triangles as uint32, row after row
QUESTION = struct.Struct("<4sQQQ")
#: an answer: MAGIC, the id of the question it answers, the status's length
#: in bytes; then the status in UTF-8
ANSWER = struct.Struct("<4sQI")
#: the longest status an answer may carry (manifold3d's are a few words)
LONGEST_STATUS = 1 << 16


class Garbled(ValueError):
    """The helper's answer is not one: a broken helper."""


def _read_exactly(stream, view):
    done = 0
    while done < len(view):
        got = stream.readinto(view[done:])
        if not got:
            raise EOFError("the other process closed the pipe")
        done += got


def _read(stream, n, dtype):
    data = np.empty((n, 3), dtype=dtype)
    if n:
        _read_exactly(stream, memoryview(data.reshape(-1)).cast("B"))
    return data


def _read_frame(stream, frame):
    head = bytearray(frame.size)
    _read_exactly(stream, memoryview(head))
    fields = frame.unpack(head)
    if fields[0] != MAGIC:
        raise Garbled(f"the helper's pipe holds {bytes(head)!r}, not a message")
    return fields[1:]


def serve(inp: BinaryIO | None = None, out: BinaryIO | None = None) -> None:
    """The helper's loop: one solid in, its status out, until the asking
    process closes the pipe. Answers go to what stdout is at the start;
    anything printed later goes to stderr."""
    inp = inp or sys.stdin.buffer
    if out is None:
        sys.stdout.flush()
        out = os.fdopen(os.dup(1), "wb")
        os.dup2(2, 1)
    while True:
        try:
            ident, n_points, n_triangles = _read_frame(inp, QUESTION)
        except EOFError:
            return
        points = _read(inp, n_points, np.float32)
        triangles = _read(inp, n_triangles, np.uint32)
        status = in_process(points, triangles).encode()[:LONGEST_STATUS]
        out.write(ANSWER.pack(MAGIC, ident, len(status)) + status)
        out.flush()


#: what the helper runs: our ``sys.path``, then this module by the name of
#: the folder it sits in (in Blender the add-on's package is ``bl_ext.…``,
#: a name only Blender sets up), then ``serve``
_CHILD = ("import importlib, json, sys; sys.path[:0] = json.loads(sys.argv[1]); "
          "importlib.import_module(sys.argv[2]).serve()")


class Helper:
    """The helper process and the pipe to it; one question at a time. A
    question unanswered after ``timeout(triangles)`` seconds (and
    ``STARTUP`` more for a helper's first, which imports numpy and
    manifold3d) ends the helper (a stopped process, a stuck library): the
    answer then comes from here."""

    #: what a new helper's first answer may take more, on a loaded machine
    STARTUP = 60.0

    def __init__(self, seconds: float = 10.0, seconds_per_triangle: float = 20e-6):
        self.lock = threading.Lock()
        self.process = None
        #: why the helper cannot be used (then ``ask`` answers here), or None
        self.broken = None
        self.seconds, self.seconds_per_triangle = seconds, seconds_per_triangle
        #: the id of the last question asked
        self.asked = 0

    def timeout(self, n_triangles: int) -> float:
        """Seconds a question on ``n_triangles`` triangles may take (manifold3d
        takes about 2 µs a triangle here; ten times that, and a start)."""
        return self.seconds + self.seconds_per_triangle * n_triangles

    def start(self) -> None:
        package = Path(__file__).resolve().parents[1]
        paths = [str(package.parent)] + [p for p in sys.path if p]
        flags = getattr(subprocess, "CREATE_NO_WINDOW", 0)  # no console on Windows
        self.process = subprocess.Popen(
            [sys.executable, "-c", _CHILD, json.dumps(paths), f"{package.name}.core.referee"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, creationflags=flags)

    def ask(self, vertices: ArrayLike, triangles: ArrayLike) -> str:
        with self.lock:
            # a helper that breaks is started again once; one that breaks as
            # soon as started will not work here
            while self.broken is None:
                fresh = self.process is None or self.process.poll() is not None
                try:
                    if fresh:
                        self.start()
                    return self._exchange(vertices, triangles, fresh)
                except TimeoutError:
                    self._stop()
                    break
                except (OSError, EOFError, ValueError) as err:
                    self._stop()
                    if fresh:
                        self.broken = f"{type(err).__name__}: {err}"
        return in_process(vertices, triangles)

    def _exchange(self, vertices, triangles, fresh):
        points, tri = _points(vertices), _triangles(triangles)
        seconds = self.timeout(len(tri)) + (self.STARTUP if fresh else 0.0)
        self.asked += 1
        ident, process = self.asked, self.process
        # the watch kills a helper that does not answer in time: the pipe's
        # read or write then ends, on every system
        late = threading.Event()

        def end():
            late.set()
            process.kill()

        watch = threading.Timer(seconds, end)
        watch.start()
        try:
            pipe = process.stdin
            pipe.write(QUESTION.pack(MAGIC, ident, len(points), len(tri)))
            for part in (points, tri):
                pipe.write(part)  # the arrays are C-contiguous: written from their memory
            pipe.flush()
            answered, length = _read_frame(process.stdout, ANSWER)
            if answered != ident or length > LONGEST_STATUS:
                raise Garbled(f"the helper answered question {answered} ({length} bytes) "
                              f"to question {ident}")
            status = bytearray(length)
            _read_exactly(process.stdout, memoryview(status))
            return status.decode()
        except (OSError, EOFError, ValueError) as err:
            if late.is_set():
                raise TimeoutError(f"no answer in {seconds:.3g} s") from err
            if isinstance(err, EOFError):
                raise EOFError(f"the helper process ended "
                               f"(exit status {process.wait()})") from None
            raise
        finally:
            watch.cancel()

    def pid(self) -> int | None:
        """The helper's process id while it runs."""
        with self.lock:
            running = self.process is not None and self.process.poll() is None
            return self.process.pid if running else None

    def close(self) -> None:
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


def ask(vertices: ArrayLike, triangles: ArrayLike) -> str:
    """manifold3d's status of the triangles as ``in_process`` gives it,
    asked of the helper process (see the module's docstring)."""
    return _helper.ask(vertices, triangles)


def close() -> None:
    """End the helper process, if one runs (the next ``ask`` starts one)."""
    _helper.close()


def helper() -> Helper:
    """This process's helper (its process id, why it cannot be used)."""
    return _helper
