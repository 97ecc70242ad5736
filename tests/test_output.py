"""Output files: all or nothing, and a bad destination is a located error."""

from __future__ import annotations

import pytest

from pnc.errors import PncError
from pnc.output import write_all


def test_a_failure_on_one_file_leaves_every_previous_file_untouched(tmp_path):
    (tmp_path / "a.txt").write_text("old a")
    (tmp_path / "b.txt").mkdir()  # renaming onto a directory fails
    with pytest.raises(PncError) as caught:
        write_all(tmp_path, {"a.txt": "new a", "b.txt": "new b"})
    assert (tmp_path / "a.txt").read_text() == "old a"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.txt"]  # no temporary files left
    assert "cannot write" in caught.value.render()


def test_written_files_have_the_ordinary_mode(tmp_path):
    (written,) = write_all(tmp_path / "new", {"x.py": "print(1)\n"})
    assert written.read_text() == "print(1)\n"
    assert written.stat().st_mode & 0o044 == 0o044  # readable by others, as open() would make it


def test_an_impossible_destination_is_a_pnc_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(PncError) as caught:
        write_all(blocker / "sub", {"x.txt": "x"})
    assert caught.value.render().startswith(f"{blocker / 'sub' / 'x.txt'}: error: cannot write")


def test_a_device_or_a_pipe_is_written_into_never_replaced(tmp_path):
    """`--trace /dev/null` must not turn /dev/null into a regular file (as
    root a rename onto it would); a FIFO stands in for the device here."""
    import os
    import stat
    import threading

    from pnc.output import write_atomically

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    write_atomically(fifo, "0.000 end stop\n")
    reader.join(timeout=10)
    assert received == [b"0.000 end stop\n"]
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]  # no staged file left beside it
