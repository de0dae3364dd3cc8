"""Reading the scripts' input files (a run's log.csv, metrics.json, runs.csv, ...) as the programs read theirs
(README.md, input files): a regular file of bounded size, checked before it is read, so that a FIFO or a device given
as an input is refused (safe_output.Refused, exit status 2) instead of being waited on or read without end."""
import io
import os
import stat

from safe_output import Refused, read_open_file

INPUT_MAX_BYTES = 1 << 30


def read_input(path, max_bytes=INPUT_MAX_BYTES):
    """The bytes of the regular file path (at most max_bytes)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as e:
        raise Refused(f"{path}: cannot open ({e.strerror})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = "a FIFO" if stat.S_ISFIFO(st.st_mode) else "a folder" if stat.S_ISDIR(st.st_mode) else "a device"
            raise Refused(f"{path} is {kind}, not a regular file")
        if st.st_size > max_bytes:
            raise Refused(f"{path} is larger than {max_bytes} bytes")
        data = read_open_file(fd, max_bytes)
        if len(data) > max_bytes:
            raise Refused(f"{path} is larger than {max_bytes} bytes")
        return data
    finally:
        os.close(fd)


def open_text(path, max_bytes=INPUT_MAX_BYTES):
    """A text stream over the regular file path (UTF-8; a byte order mark is skipped), for csv and json."""
    try:
        return io.StringIO(read_input(path, max_bytes).decode("utf-8-sig"), newline=None)
    except UnicodeDecodeError as e:
        raise Refused(f"{path}: not UTF-8 text ({e.reason})") from None
