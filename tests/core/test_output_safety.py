"""Issue 12: outputs are checked before anything is written, renamed into
place together, written only to regular files, and interrupts leave no
temporary file behind."""

import os
import signal
import stat
from pathlib import Path

import pytest

from blender_manifold_addon.core import cli
from blender_manifold_addon.core.outputs import OutputPathError, Outputs, file_writer

from .test_cli import cli as run_cli

ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "examples" / "trefoil_band.obj"


def test_a_bad_second_output_leaves_the_first_file_alone(tmp_path):
    good = tmp_path / "good.stl"
    good.write_bytes(b"previous good file")
    run = run_cli(SAMPLE, "--levels", 1, "--stl", good, "--obj", tmp_path / "missing" / "x.obj",
                  "--quiet")
    assert run.returncode == 2 and run.stderr.startswith("error: cannot write")
    assert good.read_bytes() == b"previous good file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["good.stl"]


def test_outputs_renamed_only_when_all_are_written(tmp_path):
    first, second = tmp_path / "a.stl", tmp_path / "b.obj"
    first.write_bytes(b"old a")

    def broken(f):
        f.write(b"half")
        raise RuntimeError("disk on fire")
    with pytest.raises(RuntimeError), Outputs() as out:
        out.add(first, file_writer(lambda f: f.write(b"new a")))
        out.add(second, file_writer(broken))
    assert first.read_bytes() == b"old a" and sorted(os.listdir(tmp_path)) == ["a.stl"]


def test_a_symlink_is_followed_and_kept(tmp_path):
    real, link = tmp_path / "real.stl", tmp_path / "link.stl"
    real.write_bytes(b"old")
    link.symlink_to(real)
    assert run_cli(SAMPLE, "--levels", 1, "--stl", link, "--quiet").returncode == 0
    assert link.is_symlink() and real.stat().st_size > 1000


@pytest.mark.skipif(os.name == "nt", reason="POSIX file kinds")
def test_only_regular_files_are_replaced(tmp_path):
    fifo, folder, locked = tmp_path / "pipe", tmp_path / "folder", tmp_path / "locked.stl"
    os.mkfifo(fifo)
    folder.mkdir()
    locked.write_bytes(b"keep")
    locked.chmod(0o444)
    for path, says in [(fifo, "a FIFO"), (folder, "a folder"), (locked, "read-only"),
                       ("/dev/null", "a device")]:
        run = run_cli(SAMPLE, "--levels", 1, "--stl", path, "--quiet")
        assert run.returncode == 2 and says in run.stderr, run.stderr
        assert stat.S_ISFIFO(os.stat(fifo).st_mode) and locked.read_bytes() == b"keep"
    assert sorted(os.listdir(tmp_path)) == ["folder", "locked.stl", "pipe"]
    with pytest.raises(OutputPathError, match="same file"), Outputs() as out:
        out.add(tmp_path / "x.stl", file_writer(lambda f: None))
        out.add(tmp_path / "x.stl", file_writer(lambda f: None))


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_an_interrupt_while_writing_leaves_no_temporary(tmp_path, sig, capsys):
    old = tmp_path / "model.stl"
    old.write_bytes(b"old")

    def interrupted(f):
        f.write(b"half")
        os.kill(os.getpid(), sig)  # the handler raises here, in this thread
    # Python's own Ctrl-C handler, which a process started in the background (SIGINT
    # ignored) does not get
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt) as caught, cli.interrupts_as_errors(), \
                Outputs() as out:
            out.add(old, file_writer(interrupted))
    finally:
        signal.signal(signal.SIGINT, previous)
    assert cli.interrupted(caught.value) == 128 + sig
    assert capsys.readouterr().err == f"error: interrupted by {sig.name}\n"
    assert os.listdir(tmp_path) == ["model.stl"] and old.read_bytes() == b"old"
    assert signal.getsignal(signal.SIGTERM) is not cli._terminate
