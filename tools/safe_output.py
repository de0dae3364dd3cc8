"""Writing a figure into a program's output folder under its policy (README.md, "Output folders"): the file is
created new under a temporary name (O_CREAT | O_EXCL | O_NOFOLLOW: never through a planted link), every write is
checked, then it is renamed into place. The program that runs the script has entered both names in its run record."""
import io
import os


def partial_name(name):
    stem, dot, ext = name.rpartition(".")
    return f"{stem}.partial.{ext}" if dot and stem else name + ".partial"


def save_figure(fig, out_dir, name, **kwargs):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", **kwargs)
    data = buf.getvalue()
    tmp = os.path.join(out_dir, partial_name(name))
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW | os.O_CLOEXEC, 0o666)
    try:
        view = memoryview(data)
        while view:
            n = os.write(fd, view)
            view = view[n:]
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise
    os.close(fd)
    os.rename(tmp, os.path.join(out_dir, name))
